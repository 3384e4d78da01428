# `sec` is not a unit evasolve reads; the hint lists the time units.
robot: ../../robots/astronaut_emu.urdf
end_effector: hand_com
duration: 20
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }
path: { kind: circle, radius: 0.075, period: 20 sec, plane: xy }
task_space: [x, y]
