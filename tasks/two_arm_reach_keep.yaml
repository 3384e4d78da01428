# Both hands at once on the two-arm torso, within the joint limits: the left hand reaches
# 0.25 m across the chest holding its orientation while the right hand draws a circle in front
# of the chest. Under limits: report (min-norm) the left wrist rolls 3.8 deg past its 34.4 deg
# limit; limits: keep holds it inside and lets the waist and the shoulders carry the reach.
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
    path: { kind: line, by: [0.0, -0.25, 0.0] }
    task_space: [x, y, z, rx, ry, rz]
  - link: right_hand
    path: { kind: circle, radius: 0.05, plane: yz, period: 4 }
    task_space: [x, y, z]
redundancy: { method: min-norm, posture: 0.5, tasks: stacked, limits: keep }
