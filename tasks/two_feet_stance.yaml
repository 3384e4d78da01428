# Both feet in restraints under Earth gravity: a symmetric biped on a free base, each foot
# welded where it stands, lowers its pelvis 5 cm in 2 s. The feet share the weight: at rest each
# carries half (m g / 2 = 240.3 N for the 49 kg body), and the split stays symmetric as it
# squats (see the book's "Contacts and load sharing" chapter).
robot: ../robots/biped.urdf
base: free
contacts:
  - {link: left_foot, kind: weld}
  - {link: right_foot, kind: weld}
contact_split: effort-shares
end_effector: pelvis
gravity: [0, 0, -9.81]
duration: 2 s
rate: 100
initial:
  left_hip_pitch: -20 deg
  left_knee: 40 deg
  left_ankle_pitch: -20 deg
  right_hip_pitch: -20 deg
  right_knee: 40 deg
  right_ankle_pitch: -20 deg
path:
  kind: line
  by: [0, 0, -0.05]
task_space: [x, y, z]
redundancy: { method: min-norm, posture: 0.5 }
