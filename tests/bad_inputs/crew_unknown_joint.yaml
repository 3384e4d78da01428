# A crew file for another robot: `shoulder_pitch` is not a joint of the astronaut.
knee: [-41.5, 65.1]
shoulder_pitch: [-66.4, 71.2]
