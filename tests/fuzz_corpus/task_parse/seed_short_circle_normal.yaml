robot: robots/arm7.urdf
end_effector: tool
duration: 1
rate: 40
initial: { shoulder_yaw: 20 deg, shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg }
path: { kind: circle, radius: 5 cm, plane: [0.2, 0.1, 1], direction: cw }
task_space: [x, y, z]
redundancy: { method: damped, damping: 0.05, threshold: 0.05 }
acceleration: paper
feedback: 0
