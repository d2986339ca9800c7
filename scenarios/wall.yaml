# wall: one building across the direct line.
#
# The obstacle fields of the benchmark the paper used (Mettler et al. 2010) are not published in a
# form we have; this suite rebuilds configurations of the same kind in the paper's frame.
# What it shows: a 20 m high, 80 m wide building blocks the line from start to goal. Its height
# is the paper's (20 m), so the sky stays open beside it (GPS available at the flight level
# except close under its walls) and a plan either goes around an end, flying waypoints on
# GPS, or climbs over the roof. Wall following is available along its faces.
name: wall
description: >-
  One 20 m building across the direct line: around an end or over the roof, on GPS.

map:
  origin: [-100, -50, 0]        # the paper's benchmark frame (section VI.A)
  resolution: [2, 2, 3]         # m
  size: [101, 101, 14]          # x in [-100, 100], y in [-50, 150], z in [0, 39] m
terrain: {elevation: 0}         # flat ground: the k = 0 layer is ground
obstacles:
  - {box: {min: [-40, 44, 0], max: [40, 56, 20]}, label: building}
# Start and goal are 100 m apart at z = 12 m (k = 4): the lowest lattice level from which the start
# is posable with the initial 2 m position sigma (its augmented ellipsoid reaches 10.05 m down).
# The paper flies at 10 m, which is not a lattice level of this map.
start: [0, 0, 12]
goal: [0, 100, 12]
# Every other key takes docs/model.md's benchmark value (vehicle, noises, gains, thresholds).
