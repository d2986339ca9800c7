# downtown: a grid of city blocks of varied heights, larger than the paper's map.
#
# The benchmark the paper used includes a San Diego downtown model that we do not have; this is
# our own grid city in the same units. 25 blocks of 50 m x 50 m on an 80 m pitch leave 30 m
# streets (walls 15 m from a street's centre line); heights vary from 18 m to 45 m, so a street
# between two tall blocks is GPS-denied at the flight level (sky view 2 atan(15 / 33) = 48 deg)
# while one between low blocks is not (2 atan(15 / 6) = 136 deg). The map is 440 m x 440 m x 48 m,
# 4.8 times the paper's area, at a horizontal resolution of 4 m (111 x 111 x 17 = 209 457 nodes,
# 1.5 times the paper's node count): a city-scale map at the paper's 2 m would have 830 297 nodes,
# which this version plans in about 25 s and 1 GiB (TEST4; docs/performance.md).
# What it shows: a diagonal crossing of the city (566 m straight line) where the plan has to
# string together streets with open sky, wall following along tall blocks and detours, and the
# planner's scaling beyond the paper's map.
name: downtown
description: >-
  A 440 m grid city of 25 blocks of 18 to 45 m: a diagonal crossing that strings together
  open streets, wall following along tall blocks, and detours.

map:
  origin: [-20, -20, 0]
  resolution: [4, 4, 3]         # m; the paper's vertical resolution, twice its horizontal one
  size: [111, 111, 17]          # x, y in [-20, 420], z in [0, 48] m
terrain: {elevation: 0}
obstacles:
  - {box: {min: [10, 10, 0], max: [60, 60, 21]}, label: building}
  - {box: {min: [10, 90, 0], max: [60, 140, 39]}, label: building}
  - {box: {min: [10, 170, 0], max: [60, 220, 27]}, label: building}
  - {box: {min: [10, 250, 0], max: [60, 300, 18]}, label: building}
  - {box: {min: [10, 330, 0], max: [60, 380, 33]}, label: building}
  - {box: {min: [90, 10, 0], max: [140, 60, 36]}, label: building}
  - {box: {min: [90, 90, 0], max: [140, 140, 18]}, label: building}
  - {box: {min: [90, 170, 0], max: [140, 220, 45]}, label: building}
  - {box: {min: [90, 250, 0], max: [140, 300, 30]}, label: building}
  - {box: {min: [90, 330, 0], max: [140, 380, 24]}, label: building}
  - {box: {min: [170, 10, 0], max: [220, 60, 45]}, label: building}
  - {box: {min: [170, 90, 0], max: [220, 140, 42]}, label: building}
  - {box: {min: [170, 170, 0], max: [220, 220, 24]}, label: building}
  - {box: {min: [170, 250, 0], max: [220, 300, 39]}, label: building}
  - {box: {min: [170, 330, 0], max: [220, 380, 21]}, label: building}
  - {box: {min: [250, 10, 0], max: [300, 60, 24]}, label: building}
  - {box: {min: [250, 90, 0], max: [300, 140, 33]}, label: building}
  - {box: {min: [250, 170, 0], max: [300, 220, 45]}, label: building}
  - {box: {min: [250, 250, 0], max: [300, 300, 21]}, label: building}
  - {box: {min: [250, 330, 0], max: [300, 380, 36]}, label: building}
  - {box: {min: [330, 10, 0], max: [380, 60, 30]}, label: building}
  - {box: {min: [330, 90, 0], max: [380, 140, 21]}, label: building}
  - {box: {min: [330, 170, 0], max: [380, 220, 36]}, label: building}
  - {box: {min: [330, 250, 0], max: [380, 300, 42]}, label: building}
  - {box: {min: [330, 330, 0], max: [380, 380, 27]}, label: building}
# Start and goal at z = 12 m (k = 4), the lowest level from which the start is posable (as in
# the 101 x 101 x 14 scenarios), at two opposite corners of the city.
start: [0, 0, 12]
goal: [400, 400, 12]
