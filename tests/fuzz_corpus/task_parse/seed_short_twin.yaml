robot: robots/twin_arm_torso.urdf
end_effector: right_hand
gravity: [0, 0, -9.81]
duration: 0.5
rate: 100
initial: { right_shoulder_pitch: -30 deg, right_shoulder_roll: 20 deg, right_elbow: 60 deg, left_elbow: 30 deg }
path: { kind: line, by: [0.02, 0, 0.02] }
task_space: [x, z, ry]
redundancy: { method: damped, posture: 0.5, joint_limits: 0.1 }
