# The whole-body suited astronaut carries the Spartan payload (1201.4 kg, a uniform
# 1.344 x 1.241 x 1.309 m box; the paper's Section 2.1) with both hands along a straight line
# 0.15 m forward and 0.05 m up in 30 s, microgravity. The right foot is the restraint (the
# robot's root); the left foot is held where it starts (six rows; the task gives it no reaction,
# so the right foot's restraint takes all the load). The payload is a free body held at both
# hands' centres of mass, its centre midway between them (where the paper puts it for one hand,
# at the hand's centre of mass); its inertial wrench is split between the hands by the
# least-norm split (README "Two-hand carrying"). 18 rows over the 26 joints.
# two_hand_spartan_one_hand.yaml is the same carry with the payload in the right hand alone.
robot: ../robots/astronaut_two_hand.urdf
capacity: ../robots/astronaut_two_hand.crew.yaml   # written by evasolve model from the body file
gravity: [0, 0, 0]
duration: 30
rate: 50
initial:
  right_ankle_flexion: 10 deg
  left_ankle_flexion: -10 deg
  right_knee: 20 deg
  left_knee: 20 deg
  right_hip_flexion: 10 deg
  left_hip_flexion: 10 deg
  left_shoulder_flexion: 70 deg
  right_shoulder_flexion: 70 deg
  left_elbow: 60 deg
  right_elbow: 60 deg
end_effectors:
  - link: left_foot
    path: { kind: line, by: [0, 0, 0] }
    task_space: [x, y, z, rx, ry, rz]
grasp:
  payload:
    mass: 1201.4
    box: [1.344, 1.241, 1.309]
    path: { kind: line, by: [0.15, 0.05, 0] }
  hands: [left_hand_com, right_hand_com]
redundancy: { method: min-norm, posture: 0.2 }
