robot: robots/astronaut_emu.urdf
end_effector: hand_com
duration: 1
rate: 40
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -28 deg }
path: { kind: circle, radius: 5 cm, plane: [1e200, 1e200, 1], direction: cw }
task_space: [x, y, z]
redundancy: { method: damped, damping: 0.05, threshold: 0.05 }
acceleration: paper
feedback: 0
