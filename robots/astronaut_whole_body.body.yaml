# A whole-body suited astronaut holding the Spartan payload in the right hand: a 3-D tree with
# two arms and two legs, rooted at the foot restraint under the right foot (the left foot hangs
# free; see README "Body models"). `evasolve model astronaut_whole_body.body.yaml -o
# astronaut_whole_body.urdf` writes the URDF beside it.
#
# The body is de Leva's male reference subject (1.741 m, 73.0 kg; the paper's upper-leg mass,
# 10.34 kg, is his thigh). The suit adds the PLSS of the paper's Table 1, mounted as in
# astronaut_emu.body.yaml. The EMU's per-segment mass properties (Yang et al., the paper's
# Ref. 8) are not available here: put them under suit.segments when known, e.g.
#   suit: { segments: { upper_arm: { mass: 1.2, com: 0.5, gyration: [0.3, 0.15, 0.3] } } }
# Joint ranges: the paper's Table 2 where it has the joint; abduction, rotation and deviation
# from NASA OCHMO-HB-004 Rev A's suited pressurised ranges; ankle inversion unknown (not judged)
# until a measured suited range is given under joint_limits. `evasolve model` also writes the
# crew file (strength scaled to this body) beside the URDF; `strength:` chooses its model.
name: astronaut_whole_body
layout: whole-body
anthropometry: de-leva-male
height: 1.741
mass: 73.0
notes:
  - "Whole-body suited astronaut holding the Spartan payload (1201.4 kg, 1.344 x 1.241 x 1.309 m,"
  - "the paper's task description) at the right hand's centre of mass."
suit:
  plss:
    mass: 66.46
    inertia: { ixx: 5.04525, iyy: 1.53692, izz: 3.813 }
    offset: [-0.23, 0.40, 0]
    source: >-
      the paper's Table 1 mass and Izz, a uniform box 0.813 x 0.166 x 0.50 m for Ixx and Iyy,
      mounted 0.23 m behind and 0.40 m above the mid-hip point, as in astronaut_emu.body.yaml
payload:
  mass: 1201.4
  box: [1.344, 1.241, 1.309]
  hand: right
  source: "the Spartan payload of STS-63 (the paper's Section 2.1): mass and box"
