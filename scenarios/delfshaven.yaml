# delfshaven: a real district, Rotterdam Delfshaven from its CityJSON LoD2 model (853 buildings,
# real roofs; data/cities/delfshaven.city.json, CC0, RD New + NAP heights, EPSG:7415 in the file).
#
# What it shows: the flight crosses the whole district corner to corner (1.1 km diagonal) under
# a ceiling of 24 m above the ground, below the tallest roofs (41 m, 38 m, 30 m; median 14 m),
# so it cannot climb over the city: it flies along the streets at 12 to 18 m, where the street
# canyons and the taller blocks cut the sky view below the GPS threshold (90 deg) and the
# uncertainty grows between open squares.
# The map: RD New's own grid axes, translated to the district's south-west corner on NAP 0 m
# (the lowest ground), 8 x 8 x 3 m (131 x 82 x 9 nodes). Measured on a loaded 2-core machine
# (docs/cities.md): TEST4 joint took 110 s at 4 m, 63 s at 6 m; 8 m keeps the 8 runs of the demo
# to a few minutes.
# Start in WGS84, goal in RD New, both 12 m above the ground under them (docs/formats.md forms).
name: delfshaven
description: >-
  Rotterdam Delfshaven (CityJSON LoD2, 853 buildings) crossed corner to corner under a 24 m
  ceiling, below the tallest roofs: street flying where the blocks shadow GPS. Data: CityJSON
  example dataset Rotterdam/Delfshaven (cityjson/specs), CC0 1.0.

map:
  source: ../data/cities/delfshaven.city.json   # CRS from the file: EPSG:7415
  bounds: {min: [90409, 435440], max: [91454, 436090]}
  resolution: [8, 8, 3]
  height: 24
limits:
  ceiling: {agl: 24}
start: {lat: 51.904077, lon: 4.449215, agl: 12}   # RD (90450, 435480)
goal: {x: 91400, y: 436050, agl: 12}
