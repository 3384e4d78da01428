# A waypoint so far away that the spline through it overflows: refused when the task is read.
robot: ../../robots/arm7.urdf
end_effector: tool
duration: 2
rate: 100
path:
  kind: waypoints
  points:
    - { time: 1, to: [0.05, 1.7e308, 0.02] }
    - { time: 2, by: [0.01, 0.01, 0.01] }
task_space: [x, y, z]
