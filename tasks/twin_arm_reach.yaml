# A branching tree: the two-arm torso reaches forward and up with its right hand while the left
# arm and the head, on other branches, are free to help through the shared waist or stay still.
robot: ../robots/twin_arm_torso.urdf
end_effector: right_hand
gravity: [0, 0, -9.81]
duration: 4
rate: 250
initial: { right_shoulder_pitch: -30 deg, right_shoulder_roll: 20 deg, right_elbow: 60 deg, left_elbow: 30 deg }
path:
  kind: line
  by: [0.12, -0.05, 0.10]
task_space: [x, y, z]
redundancy: { method: min-norm, posture: 0.5 }
waive:
  left_wrist: "a slip-ring wrist roll: continuous, no angle range to judge"
