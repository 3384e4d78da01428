# An angle table whose angles do not increase.
robot: ../../robots/astronaut_emu.urdf
end_effector: hand_com
duration: 1
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -20 deg }
path: { kind: circle, radius: 0.075 }
task_space: [x, y]
capacity:
  elbow: { angle: [0 deg, 90 deg, 60 deg], lower: [-40, -48, -44], upper: [40, 46, 42] }
