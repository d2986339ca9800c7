# field: several scattered buildings, with ground landmarks in some passages.
#
# The obstacle fields of the benchmark the paper used are not published in a form we have; this
# suite rebuilds configurations of the same kind in the paper's frame.
# What it shows: buildings of 20 m (the paper's height) and 36 m (taller, to shadow GPS) are
# scattered over the field. The direct line runs through a 38 m wide court between two 36 m
# buildings (walls at x = -19 and x = 19): GPS-denied at the flight level (sky view
# 2 atan(40 / 48) = 80 deg), too wide for wall following near its centre line (the walls are
# more than 15 m away), with surveyed ground landmarks every 8 m along it. Landmark navigation
# (TEST4) keeps the position fixed there where INS alone would drift. A row of trees (other:
# occupied, no walls) stands south of the court.
name: field
description: >-
  Scattered buildings; the direct line crosses a wide GPS-denied court with ground landmarks,
  where landmark navigation holds the position.

map:
  origin: [-100, -50, 0]        # the paper's benchmark frame (section VI.A)
  resolution: [2, 2, 3]         # m
  size: [101, 101, 14]          # x in [-100, 100], y in [-50, 150], z in [0, 39] m
terrain: {elevation: 0}         # flat ground: the k = 0 layer is ground
obstacles:
  - {box: {min: [-60, 30, 0], max: [-20, 70, 36]}, label: building}
  - {box: {min: [20, 30, 0], max: [60, 70, 36]}, label: building}
  - {box: {min: [-90, 90, 0], max: [-60, 120, 20]}, label: building}
  - {box: {min: [50, 90, 0], max: [80, 110, 20]}, label: building}
  - {box: {min: [-80, -30, 0], max: [-50, 0, 20]}, label: building}
  - {box: {min: [40, -20, 0], max: [70, 10, 20]}, label: building}
  - {box: {min: [-40, 12, 0], max: [-24, 16, 9]}, label: other}
landmarks:
  - [0, 30, 0]
  - [0, 38, 0]
  - [0, 46, 0]
  - [0, 54, 0]
  - [0, 62, 0]
  - [0, 70, 0]
# Start and goal are 100 m apart at z = 12 m (k = 4): the lowest lattice level from which the start
# is posable with the initial 2 m position sigma (its augmented ellipsoid reaches 10.05 m down).
# The paper flies at 10 m, which is not a lattice level of this map.
start: [0, 0, 12]
goal: [0, 100, 12]
# Every other key takes MODEL.md's benchmark value (vehicle, noises, gains, thresholds).
