# Joint strength (capacity) for astronaut_whole_body.urdf, written by `evasolve model`: edit the body file's
# `strength:` and regenerate, or replace numbers with measured ones.
#
# Body: male, age 18-25, height 1.741 m, mass 73 kg (m g h = 1246.78233 N m).
# Lower limb: Anderson, Madigan and Nussbaum 2007, J. Biomech. 40(14):3105-3113, Table 3
# means (male 18-25), peak c1 m g h with the angle (c2, c3) and concentric velocity (c4, c5)
# terms; `sign` maps the URDF angle to the paper's (flexion, dorsiflexion positive).
# Unsuited numbers are derated by the paper's suited/unsuited knee ratio, extension 0.3203337852 and flexion 0.3825940445 (measured for the knee; an ASSUMPTION for the other joints until suited measurements replace it).
# Sides are [lower, upper] in the URDF joint's sign: a positive torque drives the joint value up.
body: { sex: male, age: 18-25, height: 1.741, mass: 73 }
right_ankle_flexion:
  lower: { peak: -37.9417177914, c2: 1.391, c3: 0.408, c4: 0.987, c5: 3.558, sign: 1 }   # ankle plantarflexion: c1 0.095 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 15.7413793103, c2: 1.51, c3: -0.187, c4: 0.699, c5: 1.94, sign: 1 }   # ankle dorsiflexion: c1 0.033 x m g h 1246.78233 N m x 0.3825940445
right_knee:
  lower: { peak: -65.1, c2: 1.258, c3: 1.133, c4: 1.517, c5: 3.952, sign: 1 }   # knee extension: c1 0.163 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 41.5, c2: 0.869, c3: 0.522, c4: 2.008, c5: 5.233, sign: 1 }   # knee flexion: c1 0.087 x m g h 1246.78233 N m x 0.3825940445
right_hip_flexion:
  lower: { peak: -64.3012269939, c2: 0.958, c3: 0.932, c4: 1.578, c5: 3.19, sign: 1 }   # hip extension: c1 0.161 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 53.9022988506, c2: 0.738, c3: -0.214, c4: 2.095, c5: 4.267, sign: 1 }   # hip flexion: c1 0.113 x m g h 1246.78233 N m x 0.3825940445
left_hip_flexion:
  lower: { peak: -64.3012269939, c2: 0.958, c3: 0.932, c4: 1.578, c5: 3.19, sign: 1 }   # hip extension: c1 0.161 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 53.9022988506, c2: 0.738, c3: -0.214, c4: 2.095, c5: 4.267, sign: 1 }   # hip flexion: c1 0.113 x m g h 1246.78233 N m x 0.3825940445
left_knee:
  lower: { peak: -65.1, c2: 1.258, c3: 1.133, c4: 1.517, c5: 3.952, sign: 1 }   # knee extension: c1 0.163 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 41.5, c2: 0.869, c3: 0.522, c4: 2.008, c5: 5.233, sign: 1 }   # knee flexion: c1 0.087 x m g h 1246.78233 N m x 0.3825940445
left_ankle_flexion:
  lower: { peak: -37.9417177914, c2: 1.391, c3: 0.408, c4: 0.987, c5: 3.558, sign: 1 }   # ankle plantarflexion: c1 0.095 x m g h 1246.78233 N m x 0.3203337852
  upper: { peak: 15.7413793103, c2: 1.51, c3: -0.187, c4: 0.699, c5: 1.94, sign: 1 }   # ankle dorsiflexion: c1 0.033 x m g h 1246.78233 N m x 0.3825940445
left_shoulder_flexion: [-66.4, 71.2]   # shoulder: the paper's Table 3 -66.4 / +71.2 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
left_shoulder_rotation: [-17.5804422265, 20.3790175791]   # external / internal rotation: gymnast (RBDL GymnastWholeBody) 43.584 / 50.522 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
left_elbow: [-48.1, 45.6]   # elbow: the paper's Table 3 -48.1 / +45.6 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
left_forearm_rotation: [-5.4600051849, 5.2341184456]   # supination / pronation: gymnast (RBDL GymnastWholeBody) 13.536 / 12.976 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
left_wrist_flexion: [-17.2, 13.1]   # wrist: the paper's Table 3 -17.2 / +13.1 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
left_wrist_deviation: [-12.6746662913, 9.6143043426]   # ulnar / radial deviation: gymnast (RBDL GymnastWholeBody) 31.422 / 23.835 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
right_shoulder_flexion: [-66.4, 71.2]   # shoulder: the paper's Table 3 -66.4 / +71.2 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
right_shoulder_rotation: [-17.5804422265, 20.3790175791]   # external / internal rotation: gymnast (RBDL GymnastWholeBody) 43.584 / 50.522 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
right_elbow: [-48.1, 45.6]   # elbow: the paper's Table 3 -48.1 / +45.6 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
right_forearm_rotation: [-5.4600051849, 5.2341184456]   # supination / pronation: gymnast (RBDL GymnastWholeBody) 13.536 / 12.976 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
right_wrist_flexion: [-17.2, 13.1]   # wrist: the paper's Table 3 -17.2 / +13.1 N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = 1
right_wrist_deviation: [-12.6746662913, 9.6143043426]   # ulnar / radial deviation: gymnast (RBDL GymnastWholeBody) 31.422 / 23.835 N m x m h / (69.6 kg x 1.732 m) = 1.054300722 x suited 0.3825940445: an upper bound
# No published strength was found for: right_ankle_inversion, right_hip_rotation, right_hip_abduction, left_hip_abduction, left_hip_rotation, left_ankle_inversion, left_shoulder_abduction, right_shoulder_abduction. They have no capacity, so a task that moves them
# is UNDETERMINED until measured values are added here, e.g. `right_ankle_inversion: [-30, 30]`, or they are
# waived with `right_ankle_inversion: none  # not loaded in this task`.
