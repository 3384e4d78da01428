# Joint strength (capacity) of the suited astronaut of robots/astronaut_emu.urdf, for
# evasolve tasks: `capacity: ../robots/astronaut_emu.crew.yaml`.
#
# Each entry is [lower, upper] in N m: the most negative and the most positive torque the
# muscles can give at the joint, in the URDF joint's own sign convention (a positive torque
# drives the joint value up).
#
# Sign mapping. The URDF follows the paper's joint conventions (its Fig. 1 and Table 2 ranges:
# hip 0 / -70 deg, knee 120 / 0 deg, ...), so the paper's Table 3 values map unchanged:
# "upper" is the positive torque, "lower" the negative one.
#   wrist    +13.1 / -17.2   paper Table 3 (its Refs. 11-12, EVA context)
#   elbow    +45.6 / -48.1   paper Table 3
#   shoulder +71.2 / -66.4   paper Table 3
#   knee     +65.1 / -41.5   paper Table 3
# The paper gives no hip or ankle strength. These come from Anderson, Madigan and Nussbaum
# 2007, J. Biomech. 40(14):3105-3113, peak isometric torque c1 m g h with the male 18-25 mean
# c1, evaluated for the de Leva reference male (1.741 m, 73.0 kg, m g h = 1246.8 N m):
#   hip extension 0.161 -> 200.7 N m, hip flexion 0.113 -> 140.9 N m;
#   ankle plantarflexion 0.095 -> 118.4 N m, dorsiflexion 0.033 -> 41.1 N m.
# URDF signs: the hip's negative direction is flexion (the trunk leans forward), so
# hip: [-140.9, 200.7]; the ankle's positive direction tilts the shank forward over the foot
# (dorsiflexion), so ankle: [-118.4, 41.1].
# These two are unsuited strengths: the suit lowers them (the paper's suited knee, 65.1 N m,
# is about a third of Anderson's unsuited knee extension), so treat the hip and ankle margins
# as optimistic until suited measurements replace them.
# The body these numbers belong to: the hip and ankle are evaluated for de Leva's reference male,
# and the paper's Table 3 subject is taken as him. A model generated for another body (its URDF
# records its height and mass) is warned about when it uses this file; --strict refuses it.
body: { sex: male, age: 18-25, height: 1.741, mass: 73 }
wrist: [-17.2, 13.1]
elbow: [-48.1, 45.6]
shoulder: [-66.4, 71.2]
hip: [-140.9, 200.7]
knee: [-41.5, 65.1]
ankle: [-118.4, 41.1]
