# A hand on a handrail and no foot restraint: the whole-body suited astronaut holds a handrail
# with the left hand (base: {attached: left_hand_com}: the hand is welded to the world where it
# starts, the rest of the body moves about it) and moves a 20 kg tool box with the right hand
# 0.20 m forward and 0.10 m up in 10 s, microgravity. The handrail carries everything the motion
# needs: the body's own inertia and the tool's. 26 joints and the six base coordinates for six
# held rows and three task rows (see the book's "Free floating" chapter, "A hand on a handrail").
robot: ../robots/astronaut_two_hand.urdf
capacity: ../robots/astronaut_two_hand.crew.yaml   # written by evasolve model from the body file
base: {attached: left_hand_com}
gravity: [0, 0, 0]
payload: {attach: right_hand_com, name: tool, mass: 20, box: [0.2, 0.2, 0.2], offset: [0, -0.16, 0]}   # beyond the fingers
duration: 10
rate: 50
initial:
  right_ankle_flexion: 10 deg
  left_ankle_flexion: -10 deg
  right_knee: 20 deg
  left_knee: 20 deg
  right_hip_flexion: 10 deg
  left_hip_flexion: 10 deg
  left_shoulder_flexion: 70 deg
  left_shoulder_abduction: 10 deg
  right_shoulder_abduction: 10 deg
  right_shoulder_flexion: 70 deg
  left_elbow: 60 deg
  right_elbow: 60 deg
end_effector: tool
path: { kind: line, by: [0.2, 0, 0.1] }
task_space: [x, y, z]
redundancy: { method: min-norm, posture: 0.2, limits: keep }
