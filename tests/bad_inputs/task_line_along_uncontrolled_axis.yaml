# A line that also moves 5 cm along z, which the task does not control.
robot: ../../robots/arm7.urdf
end_effector: tool
duration: 2
rate: 100
initial: { shoulder_yaw: 20 deg, shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg }
path:
  kind: line
  by: [0.05, 0.02, 5 cm]
task_space: [x, y]
