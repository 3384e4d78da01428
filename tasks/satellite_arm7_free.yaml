# A free-flying robot: the satellite of robots/satellite_arm7.urdf (its root joint is floating,
# so the base is free) moves its tool 0.25 m along a line in 4 s with the tool's orientation held,
# all six rows. The satellite moves and turns back against the arm; its momentum stays zero.
robot: ../robots/satellite_arm7.urdf
end_effector: tool
duration: 4
rate: 100
initial: { shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.1, wrist_pitch: -40 deg }
path:
  kind: line
  by: [0.15, 0.1, -0.15]
task_space: [x, y, z, rx, ry, rz]
redundancy: { method: damped, posture: 0.5 }
