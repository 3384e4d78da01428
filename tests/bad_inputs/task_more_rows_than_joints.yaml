# Six task rows on a link that five degrees of freedom move: the waist, the right arm's four
# joints, and the finger, a mimic of the wrist (the same degree of freedom, counted once).
robot: ../../robots/twin_arm_torso.urdf
end_effector: right_finger_link
duration: 2
rate: 100
initial: { right_shoulder_pitch: -30 deg, right_shoulder_roll: 20 deg, right_elbow: 60 deg }
path:
  kind: line
  by: [0.05, 0, 0]
task_space: [x, y, z, rx, ry, rz]
redundancy: { method: damped }
