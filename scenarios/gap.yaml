# gap: two buildings with a passage between them.
#
# The obstacle fields of the benchmark the paper used are not published in a form we have; this
# suite rebuilds configurations of the same kind in the paper's frame.
# What it shows: two buildings leave a 22 m passage (walls at x = -11 and x = 11) on the
# direct line. They are 30 m high, not the paper's 20 m, so that the passage is GPS-denied at the
# flight level (sky view 2 atan(24 / 36) = 67 deg < 90 deg): with GPS and INS only (TEST1) the
# 20 m of dead reckoning through it grows the uncertainty beyond the passage's clearance, so the
# plan goes around or over; optical flow (TEST2, flat ground in view) or wall following (TEST3)
# carries the vehicle through.
name: gap
description: >-
  Two 30 m buildings with a 22 m GPS-denied passage on the line: vision or wall following
  threads it, GPS and INS alone go around or over.

map:
  origin: [-100, -50, 0]        # the paper's benchmark frame (section VI.A)
  resolution: [2, 2, 3]         # m
  size: [101, 101, 14]          # x in [-100, 100], y in [-50, 150], z in [0, 39] m
terrain: {elevation: 0}         # flat ground: the k = 0 layer is ground
obstacles:
  - {box: {min: [-70, 40, 0], max: [-12, 60, 30]}, label: building}
  - {box: {min: [12, 40, 0], max: [70, 60, 30]}, label: building}
# Start and goal are 100 m apart at z = 12 m (k = 4): the lowest lattice level from which the start
# is posable with the initial 2 m position sigma (its augmented ellipsoid reaches 10.05 m down).
# The paper flies at 10 m, which is not a lattice level of this map.
start: [0, 0, 12]
goal: [0, 100, 12]
# Every other key takes docs/model.md's benchmark value (vehicle, noises, gains, thresholds).
