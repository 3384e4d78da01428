# ILLUSTRATIVE suit resistance for robots/astronaut_emu.urdf: the mechanism, not a measured
# suit. Use it as `suit: ../robots/emu_suit.example.yaml` to see how suit torques enter the
# efforts (effort = tau + suit); replace every number before drawing conclusions.
#
# Format, per URDF joint: `angle` (joint values, increasing; radians or `deg`), `torque` (N m
# the muscles must add to hold each angle against the suit, in the joint's sign convention;
# interpolated linearly, held beyond the ends) and `damping` (N m s/rad, opposing motion).
#
# Where real numbers come from: joint-torque tests of the pressurised suit (29.6 kPa, 4.3 psi,
# for the EMU), e.g. Schmidt 2001 (MIT PhD, hdl 1721.1/8105; SAE 2001-01-2162), Matty 2010
# (NTRS 20100017776), Rahn 1997 and Frazer 2003 (MIT SM theses): fill `torque` from the torque
# needed to hold each angle (the mean of the loading and unloading branches where the data
# show hysteresis) and `damping` from tests at several rates.
#
# The only magnitude used here: EMU elbow torques published on a -5 to 20 N m axis over
# 25-105 deg of flexion. The shapes and the other joints are made up to be of that order.
elbow: { angle: [25 deg, 65 deg, 105 deg], torque: [1.0, 6.0, 15.0], damping: 0.3 }
shoulder: { angle: [0 deg, 90 deg, 180 deg], torque: [0.0, 8.0, 20.0], damping: 0.3 }
knee: { angle: [0 deg, 60 deg, 120 deg], torque: [0.0, 8.0, 20.0], damping: 0.5 }
hip: { angle: [-70 deg, -35 deg, 0 deg], torque: [-20.0, -8.0, 0.0], damping: 0.5 }
ankle: { damping: 0.2 }
wrist: { angle: [-28.3 deg, 0 deg, 22.8 deg], torque: [-2.0, 0.0, 2.0], damping: 0.05 }
