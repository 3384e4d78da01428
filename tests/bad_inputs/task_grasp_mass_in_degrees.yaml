# An angle unit on the grasped payload's mass.
robot: ../../robots/two_arm_torso.urdf
gravity: [0, 0, -9.81]
duration: 3
rate: 200
initial:
  left_shoulder_pitch: -40 deg
  left_shoulder_roll: 10 deg
  left_elbow: -70 deg
  right_shoulder_pitch: -40 deg
  right_shoulder_roll: 10 deg
  right_elbow: -70 deg
grasp:
  payload:
    mass: 30 deg
    box: [0.25, 0.36, 0.2]
    offset: [0.06, 0, 0]          # the centre of mass ahead of the midpoint of the palms
    path: { kind: line, by: [0.06, 0, 0.08], period: 2.5 }
    rotate: [0, 0, 15 deg]
  hands: [left_hand, right_hand]
redundancy: { method: min-norm, posture: 0.5 }
