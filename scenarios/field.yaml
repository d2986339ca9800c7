# field: several scattered buildings, with ground landmarks in some passages.
#
# The obstacle fields of the benchmark the paper used are not published in a form we have; this
# suite rebuilds configurations of the same kind in the paper's frame.
# What it shows: 20 m buildings (the paper's height) are scattered over the field, and the direct
# line crosses a 26 m wide court between two 39 m glass towers (walls at x = -13 and x = 13).
# They are labelled `other`: occupied, but their mirror facades give the wall-following camera and
# range sensor nothing to track. The towers are taller than the paper's obstacles so that the
# court is GPS-denied at the flight level (sky view 2 atan(14 / 27) = 55 deg) and up to z = 24 m;
# two rows of 3 m planters (also `other`) make the ground in view uneven, so optical flow is
# unavailable there; surveyed ground landmarks lie every 8 m along the court's centre line.
# Landmark navigation (TEST4) holds the position through the court at the flight level, where
# GPS and INS alone (TEST1) must climb to z = 27 m for open sky or go around the towers.
name: field
description: >-
  Scattered buildings; the direct line crosses a GPS-denied court between glass towers, with
  ground landmarks: landmark navigation holds the position there.

map:
  origin: [-100, -50, 0]        # the paper's benchmark frame (section VI.A)
  resolution: [2, 2, 3]         # m
  size: [101, 101, 14]          # x in [-100, 100], y in [-50, 150], z in [0, 39] m
terrain: {elevation: 0}         # flat ground: the k = 0 layer is ground
obstacles:
  - {box: {min: [-50, 30, 0], max: [-14, 70, 39]}, label: other}    # glass towers
  - {box: {min: [14, 30, 0], max: [50, 70, 39]}, label: other}
  - {box: {min: [-90, 90, 0], max: [-60, 120, 20]}, label: building}
  - {box: {min: [50, 90, 0], max: [80, 110, 20]}, label: building}
  - {box: {min: [-80, -30, 0], max: [-50, 0, 20]}, label: building}
  - {box: {min: [40, -20, 0], max: [70, 10, 20]}, label: building}
  - {box: {min: [-40, 12, 0], max: [-24, 16, 9]}, label: other}
  - {box: {min: [-6, 32, 0], max: [-4, 68, 3]}, label: other}      # planters
  - {box: {min: [4, 32, 0], max: [6, 68, 3]}, label: other}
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
# Every other key takes docs/model.md's benchmark value (vehicle, noises, gains, thresholds).
