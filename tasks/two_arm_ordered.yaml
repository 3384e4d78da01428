# The two-arm reach with strict priority: the left hand first, the right hand in what it leaves.
# orientation while the right hand draws a circle in front of the chest. The 9 task rows are
# stacked into one system over the 13 joints (waist shared by both arms).
robot: ../robots/two_arm_torso.urdf
gravity: [0, 0, -9.81]
duration: 4
rate: 250
initial:
  left_shoulder_pitch: -40 deg
  left_shoulder_roll: 10 deg
  left_elbow: -70 deg
  right_shoulder_pitch: -40 deg
  right_shoulder_roll: 10 deg
  right_elbow: -70 deg
end_effectors:
  - link: left_hand
    path: { kind: line, by: [0.10, 0.05, 0.08] }
    task_space: [x, y, z, rx, ry, rz]
  - link: right_hand
    path: { kind: circle, radius: 0.05, plane: yz, period: 4 }
    task_space: [x, y, z]
redundancy: { method: min-norm, posture: 0.5, tasks: ordered }
