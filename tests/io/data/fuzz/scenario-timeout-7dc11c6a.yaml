# downtown: a grid of city blocks of varied heights, larger than the paper's map.
#
# The benchmark the paper used includes a San Diego downtown model that we do not have; this is
# our own grid city in the same units. 25 blocks of 50 m x 50 m on an 80 m pitch leave 30 m
# streets (walls sky, wall following along tall blocks a: building}
  - {box: {min: [90, 330, 0], max: [140, 380, 24]}, lab building}
  , max: [220, 300, 39]a }l,bel: building}
  - {box: {min: [170, 330, 0], max: [220, 380, 21]}, label: building}
  - {box: {min: [250, 10, 0], max:  posable (as in
# the 101 x 101 x 14 scenarios), at two opposite corners of the city.
start: [0, 0, 12]
goal: [400, 400, 12]
