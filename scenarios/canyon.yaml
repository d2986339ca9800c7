# canyon: a long passage between tall buildings.
#
# The obstacle fields of the benchmark the paper used are not published in a form we have; this
# suite rebuilds configurations of the same kind in the paper's frame.
# What it shows: two 39 m buildings (taller than the paper's 20 m: they reach the top of the map,
# so nothing flies over them) leave a 60 m long, 22 m wide canyon on the direct line. At the
# flight level the sky view is 2 atan(24 / 54) = 48 deg, far below the 90 deg GPS threshold, and
# 17 s of INS-only flight grows the uncertainty far beyond the 12 m of clearance. Two rows of
# kiosks and trees (label other, 3 m high) 4 m either side of the centre line put uneven ground in
# the downward camera's view, so optical flow is unavailable there too. TEST1 and TEST2
# must go around the 120 m wide block (or climb to z = 30 m, where the sky opens to 106 deg);
# TEST3 and TEST4 fly the canyon at the flight level following a wall, on a much shorter path.
name: canyon
description: >-
  A 60 m long, 22 m wide GPS-denied canyon between 39 m buildings: wall following flies it,
  GPS and INS alone go around.

map:
  origin: [-100, -50, 0]        # the paper's benchmark frame (section VI.A)
  resolution: [2, 2, 3]         # m
  size: [101, 101, 14]          # x in [-100, 100], y in [-50, 150], z in [0, 39] m
terrain: {elevation: 0}         # flat ground: the k = 0 layer is ground
obstacles:
  - {box: {min: [-60, 20, 0], max: [-12, 80, 39]}, label: building}
  - {box: {min: [12, 20, 0], max: [60, 80, 39]}, label: building}
  - {box: {min: [-4, 22, 0], max: [-4, 78, 3]}, label: other}      # kiosks and trees
  - {box: {min: [4, 22, 0], max: [4, 78, 3]}, label: other}
# Start and goal are 100 m apart at z = 12 m (k = 4): the lowest lattice level from which the start
# is posable with the initial 2 m position sigma (its augmented ellipsoid reaches 10.05 m down).
# The paper flies at 10 m, which is not a lattice level of this map.
start: [0, 0, 12]
goal: [0, 100, 12]
# Every other key takes docs/model.md's benchmark value (vehicle, noises, gains, thresholds).
