robot: light_finger.urdf
end_effector: tip
gravity: [0, 0, -9.81]
duration: 1
rate: 100
initial: { shoulder: 30 deg, elbow: 40 deg, finger_roll: 10 deg }
path: { kind: circle, radius: 0.03, plane: yz }
task_space: [y, z]
