# The hip's range is -70..0 degrees: 0.5 degrees is outside it, and the limit table would only
# show it after the solve.
robot: ../../robots/astronaut_emu.urdf
end_effector: hand_com
duration: 2
rate: 100
initial:
  ankle: 21 deg
  knee: 47 deg
  hip: 0.5 deg
  shoulder: 44 deg
  elbow: 130 deg
  wrist: -28 deg
path: { kind: circle, radius: 0.075, plane: xy }
task_space: [x, y]
