# The paper's astronaut pushes the Spartan payload 0.3 m forward in 10 s with a minimum-jerk time
# law, holding the hand's orientation (rz), feet restrained, microgravity. Min-norm takes the wrist
# about 3.5 deg past its -28.3 deg limit (Table 2); `limits: keep` finds a motion within the range.
robot: ../robots/astronaut_emu.urdf
capacity: ../robots/astronaut_emu.crew.yaml   # the paper's Table 3 strengths, Anderson et al. 2007 for hip and ankle
end_effector: hand_com
gravity: [0, 0, 0]
duration: 10
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }   # Table 1
path:
  kind: line
  by: [0.3, 0, 0]
task_space: [x, y, rz]
redundancy: { method: min-norm, limits: keep }
