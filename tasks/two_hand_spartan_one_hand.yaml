# The carry of two_hand_spartan.yaml with the Spartan payload in the right hand alone (the
# payload a link of astronaut_whole_body.urdf, at the right hand's centre of mass): the right
# hand follows the same line, holding its orientation, and the left hand is free. For the
# comparison of peak torques in README "Two-hand carrying".
robot: ../robots/astronaut_whole_body.urdf
capacity: ../robots/astronaut_whole_body.crew.yaml   # written by evasolve model from the body file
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
  - link: right_hand_com
    path: { kind: line, by: [0.15, 0.05, 0] }
    task_space: [x, y, z, rx, ry, rz]
  - link: left_foot
    path: { kind: line, by: [0, 0, 0] }
    task_space: [x, y, z, rx, ry, rz]
redundancy: { method: min-norm, posture: 0.2 }
