# delfshaven: a real district, Rotterdam Delfshaven from its CityJSON LoD2 model (853 buildings,
# real roofs; data/cities/delfshaven.city.json, CC0, RD New + NAP heights, EPSG:7415 in the file).
#
# What it shows: the flight crosses the whole district corner to corner (1.1 km diagonal) under
# a ceiling of 30 m above the ground, below the tallest roofs (41 m, 38 m, 30 m; median 14 m).
# With the 8 m safety distance kept from the real facades (not only from voxel centres) the
# narrow street canyons are closed at this resolution, so the plans climb from 15 m to the
# ceiling and cross over the lower roofs, around the tall blocks; GPS is shadowed only near the
# ends (TEST2/TEST4 switch to optical flow there). A street-canyon flight needs a finer lattice
# (4 m or less, several times the planning time).
# The map: RD New's own grid axes, translated to the district's south-west corner on NAP 0 m
# (the lowest ground), 6 x 6 x 3 m (175 x 109 x 11 nodes), voxelized by cells (docs/cities.md):
# a node is building when its cell meets a solid, and the safety test keeps the vehicle's
# ellipsoid off the whole cell, so the 8 m safety distance holds against the real walls
# (tests/mission/check_facades.py). That costs clearance: the widened ellipsoid needs about
# 13 m from a node to the next building cell, so the narrow streets are closed at this
# resolution, and start and goal sit 15 m above the ground (the ground's cells and the start's
# 2 m initial sigma leave no room at 12 m).
# Start in WGS84, goal in RD New, both 15 m above the ground under them (docs/formats.md forms).
name: delfshaven
description: >-
  Rotterdam Delfshaven (CityJSON LoD2, 853 buildings) crossed corner to corner under a 30 m
  ceiling, below the tallest roofs, the 8 m safety distance kept from the real facades: over
  the lower roofs and around the tall blocks. Data: CityJSON
  example dataset Rotterdam/Delfshaven (cityjson/specs), CC0 1.0.

map:
  source: ../data/cities/delfshaven.city.json   # CRS from the file: EPSG:7415
  bounds: {min: [90409, 435440], max: [91454, 436090]}
  resolution: [6, 6, 3]
  height: 30
limits:
  ceiling: {agl: 30}
start: {lat: 51.904077, lon: 4.449215, agl: 15}   # RD (90450, 435480)
goal: {x: 91400, y: 436050, agl: 15}
