robot: robots/arm7.urdf
end_effector: tool
gravity: [-2.776611328125, -2.776611328125, -2.776611328125]
duration: 0.7994003295898438
rate: 79.94003295898438
initial: { shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg, shoulder_yaw: -41.649169921875 }
path:
  kind: waypoints
  points:
    - { time: 0.4343137254901961, to: [-0.011569213867187497, -0.011569213867187497, 0.011959838867187503], rotate: [0.07175903320312499, 0.09293518066406248, 0.09293518066406248] }
    - { time: 0.6372549019607843, to: [0.046228027343750006, 1.7e308, 0.015489196777343756] }
    - { time: 1.3421568627450982, by: [0.015489196777343756, 0.015489196777343756, 0.015489196777343756] }
task_space: [x, rx, ry, rz]
redundancy: { method: weighted, weights: { wrist_roll: 6.235383605957031 } }
