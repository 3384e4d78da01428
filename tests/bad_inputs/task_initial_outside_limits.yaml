# `knee: 47` is 47 rad (2693 degrees), far beyond the knee's 0..120 degrees: `47 deg` was meant.
robot: ../../robots/astronaut_emu.urdf
end_effector: hand_com
duration: 2
rate: 100
initial: { ankle: 21 deg, knee: 47, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }
path: { kind: circle, radius: 0.075, plane: xy }
task_space: [x, y]
