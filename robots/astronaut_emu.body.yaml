# The suited (EMU) astronaut of "Modeling and Verification of an Astronaut Handling Large-mass
# Payload": seven segments, six revolute joints in the sagittal plane, feet restrained, holding
# the Spartan payload. `evasolve model astronaut_emu.body.yaml -o astronaut_emu.urdf` writes the
# URDF beside it (tests/it/body_model.rs checks that the two agree).
#
# Sources, tagged in each `source`:
#   [T1] the paper's Table 1 (segment length, mass, Iz about the segment's centre of mass);
#   [T2] Table 2 (EMU joint range of motion); [T3] Table 3 (reference joint torques);
#   [W]  Winter, Biomechanics and Motor Control of Human Movement, 4th ed., 2009, Table 4.1
#        (Dempster's centre-of-mass fractions, from the proximal end);
#   [dL] de Leva 1996, J. Biomech. 29(9):1223-1230, Table 4 (male radii of gyration
#        sagittal / transverse / longitudinal): only their ratios are used, to derive Ixx and
#        Iyy from the [T1] Izz as Ixx = Izz (r_sag / r_trans)^2, Iyy = Izz (r_long / r_trans)^2
#        (x antero-posterior, y along the segment, z medio-lateral; rounded as written);
#   [A]  an assumption of this model, explained where it is made.
name: astronaut_emu
layout: sagittal
notes:
  - "Planar model of a suited (EMU) astronaut, feet restrained, holding the Spartan payload, after"
  - "\"Modeling and Verification of an Astronaut Handling Large-mass Payload\" (its Tables 1-3)."
  - "Tags: [T1] [T2] [T3] the paper's Tables 1-3; [W] Winter 2009 Table 4.1 (Dempster);"
  - "[dL] de Leva 1996 Table 4 male radii-of-gyration ratios (Ixx, Iyy from the T1 Izz); [A] assumption."
  - "Initial posture (Table 1): ankle 21, knee 47, hip -52, shoulder 44, elbow 130, wrist -28 deg."
  - "Only Izz matters for motion in the x-y plane; Ixx and Iyy make the tensors complete and physical."
  - "Off-diagonal terms are zero (segment axes are principal axes) [A]."
segments:
  foot:
    length: 0.27
    mass: 2.5
    com: [0.075, -0.04, 0]
    inertia: { ixx: 0.0028, iyy: 0.0120, izz: 0.0109 }
    source: >-
      not in [T1]: foot 0.0145 x 75 kg body mass = 1.09 kg [W] plus about 1.4 kg for the EMU boot
      and its restraint interface [A]; centre of mass halfway between the ankle and the head of
      the second metatarsal [W], 0.075 m forward and 0.04 m below the ankle for a booted foot
      about 0.27 m long [A]; inertia from the [dL] foot radii x 0.27 m (0.124 about x, 0.257
      about y, 0.245 about z)
  lower_leg:
    length: 0.41
    mass: 4.04
    com: 0.433
    inertia: { ixx: 0.065587, iyy: 0.010831, izz: 0.063 }
    source: "shank + EMU leg: length, mass, Izz [T1]; centre of mass from the knee [W]; Ixx, Iyy [dL] shank 0.251/0.246/0.102"
  upper_leg:
    length: 0.3875
    mass: 10.34
    com: 0.433
    inertia: { ixx: 0.178, iyy: 0.036509, izz: 0.178 }
    source: "thigh + EMU leg: length, mass, Izz [T1]; centre of mass from the hip [W]; Ixx, Iyy [dL] thigh 0.329/0.329/0.149"
  trunk:
    length: 0.6275
    mass: 28.61
    com: 0.5
    inertia: { ixx: 0.450392, iyy: 0.119568, izz: 0.392 }
    source: >-
      trunk with the EMU hard upper torso, hip to shoulder (the seven-segment model has no head
      segment): length, mass, Izz [T1]; centre of mass at mid-length [W]; Ixx, Iyy [dL] trunk
      0.328/0.306/0.169
  upper_arm:
    length: 0.397
    mass: 2.05
    com: 0.436
    inertia: { ixx: 0.016838, iyy: 0.005175, izz: 0.015 }
    source: "upper arm + EMU arm: length, mass, Izz [T1]; centre of mass from the shoulder [W]; Ixx, Iyy [dL] upper arm 0.285/0.269/0.158"
  forearm:
    length: 0.309
    mass: 1.45
    com: 0.430
    inertia: { ixx: 0.010847, iyy: 0.002085, izz: 0.010 }
    source: "forearm + EMU arm: length, mass, Izz [T1]; centre of mass from the elbow [W]; Ixx, Iyy [dL] forearm 0.276/0.265/0.121"
  hand:
    length: 0.207
    mass: 0.53
    com: 0.506
    inertia: { ixx: 0.0014986, iyy: 0.000611, izz: 0.001 }
    source: "hand + EMU glove: length, mass, Izz [T1]; centre of mass from the wrist [W]; Ixx, Iyy [dL] hand 0.628/0.513/0.401"
suit:
  plss:
    mass: 66.46
    inertia: { ixx: 5.04525, iyy: 1.53692, izz: 3.813 }
    offset: [-0.23, 0.40, 0]
    source: >-
      mass and Izz [T1]; a uniform box of height h = 0.813 m [T1] (y), depth d (x) and width
      w = 0.50 m [A] (z): Izz = m (h^2 + d^2) / 12 = 3.813 gives d = 0.166 m, then
      Ixx = m (h^2 + w^2) / 12 and Iyy = m (d^2 + w^2) / 12. Mounted [A] 0.23 m behind the trunk
      axis (the back of the suited torso about 0.15 m behind it: half a 50th-percentile male chest
      depth of about 0.24 m, NASA-STD-3000 Vol. I Sec. 3, plus about 0.03 m of cooling garment,
      bladder and shell; plus half the PLSS depth) and 0.40 m above the hip: the PLSS spans from
      about hip level to about 0.18 m above the shoulder joints, behind the helmet neck ring
joint_limits:
  # [T2] ranges; effort: the larger magnitude of the two [T3] reference torques (0 = no
  # reference limit: the paper gives none for the hip and ankle); velocity 2 rad/s [A].
  ankle: { lower: -40 deg, upper: 40 deg, effort: 0, velocity: 2.0 }
  knee: { lower: 0 deg, upper: 120 deg, effort: 65.1, velocity: 2.0 }
  hip: { lower: -70 deg, upper: 0 deg, effort: 0, velocity: 2.0 }
  shoulder: { lower: 0 deg, upper: 180 deg, effort: 71.2, velocity: 2.0 }
  elbow: { lower: 0 deg, upper: 130 deg, effort: 48.1, velocity: 2.0 }
  wrist: { lower: -28.3 deg, upper: 22.8 deg, effort: 17.2, velocity: 2.0 }
payload:
  mass: 1201.4
  box: [1.344, 1.241, 1.309]
  inertia: { ixx: 325.7358, iyy: 352.3923, izz: 334.8 }
  rpy: [0, 0, -120 deg]
  source: >-
    the Spartan payload: mass and Izz [T1], box 1.344 x 1.241 x 1.309 m (the paper's task
    description). Table 1's Izz matches the 1.344 x 1.241 face (m (1.344^2 + 1.241^2) / 12 =
    335.0), so those edges lie along x and y and 1.309 m along z; Ixx = m (1.241^2 + 1.309^2) /
    12, Iyy = m (1.344^2 + 1.309^2) / 12, Izz kept at [T1]. The frame is turned by -120 deg
    about z [A] so that in the initial posture (the hand turned +120 deg from its zero
    direction) the box edges are horizontal and vertical
