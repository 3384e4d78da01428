# Both hands of the two-arm torso hold a 6 kg box (0.25 x 0.36 x 0.2 m) between the palms and
# lift it 0.08 m while carrying it 0.06 m forward and turning it 15 deg about the vertical, in
# 2.5 s under gravity. The box is a free body: each hand stays where it gripped it, and the
# payload's weight and inertia are shared between the hands by the least-norm split (README
# "Two-hand carrying"). 12 rows (6 per hand) over the 13 joints.
robot: ../robots/two_arm_torso.urdf
gravity: [0, 0, -9.81]
duration: 3
rate: 200
initial:
  left_shoulder_pitch: -40 deg
  left_shoulder_roll: 10 deg
  left_elbow: -70 deg
  right_shoulder_pitch: -40 deg
  right_shoulder_roll: 10 deg
  right_elbow: -70 deg
grasp:
  payload:
    mass: 6
    box: [0.25, 0.36, 0.2]
    offset: [0.06, 0, 0]          # the centre of mass ahead of the midpoint of the palms
    path: { kind: line, by: [0.06, 0, 0.08], period: 2.5 }
    rotate: [0, 0, 15 deg]
  hands: [left_hand, right_hand]
redundancy: { method: min-norm, posture: 0.5 }
