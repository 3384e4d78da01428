# A suit table with two torques for three angles.
robot: ../../robots/astronaut_emu.urdf
end_effector: hand_com
duration: 1
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -20 deg }
path: { kind: circle, radius: 0.075 }
task_space: [x, y]
suit:
  knee: { angle: [0 deg, 60 deg, 120 deg], torque: [0, 8], damping: 0.5 }
