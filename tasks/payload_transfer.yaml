# The astronaut carries the Spartan payload along a straight line to a worksite 0.15 m forward and
# 0.05 m up, with a minimum-jerk time law, keeping the hand's orientation (rz) fixed. The damped
# method with a posture goal keeps the body near its initial posture through the move.
robot: ../robots/astronaut_emu.urdf
capacity: ../robots/astronaut_emu.crew.yaml   # the paper's Table 3 strengths, Anderson et al. 2007 for hip and ankle
end_effector: hand_com
duration: 30
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -20 deg }
path:
  kind: line
  by: [0.15, 0.05, 0]
task_space: [x, y, rz]
redundancy: { method: damped, damping: 0.05, threshold: 0.05, posture: 0.2 }
