# Move, then hold: the astronaut carries a 600 kg box through two waypoints (5 s and 10 s) and
# holds it there until the end of the 20 s run. The waypoints' minimum-jerk spline starts and
# ends at rest with zero acceleration, so the torques rise from zero at t = 0 and fall back to
# zero at 10 s without a step, and the dynamic replay verifies across the start of the hold.
robot: ../robots/astronaut_emu.urdf
end_effector: hand_com
gravity: [0, 0, 0]
duration: 20
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }
path:
  kind: waypoints
  points:
    - { time: 5, by: [0.05, 0.03, 0] }
    - { time: 10, by: [0.10, 0.05, 0] }
task_space: [x, y]
payload: { link: payload, mass: 600, box: [1.0, 0.8, 0.9] }
