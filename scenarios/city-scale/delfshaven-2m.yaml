# delfshaven-2m: scenarios/delfshaven.yaml at the paper's resolution, 2 x 2 x 3 m (issue 16's
# city-scale case): the same district (CityJSON LoD2, 853 buildings, RD New + NAP heights), the
# same corner-to-corner crossing under the 24 m ceiling, below the tallest roofs (41 m), with
# 523 x 326 x 9 = 1.53 M nodes (the demo's 8 m map has 97 k). Kept out of scenarios/ itself so
# that the suite's loops over scenarios/*.yaml stay quick; docs/performance.md has its run.
name: delfshaven-2m
description: >-
  Rotterdam Delfshaven (CityJSON LoD2, 853 buildings) crossed corner to corner under a 24 m
  ceiling, below the tallest roofs: street flying where the blocks shadow GPS. Data: CityJSON
  example dataset Rotterdam/Delfshaven (cityjson/specs), CC0 1.0.

map:
  source: ../../data/cities/delfshaven.city.json   # CRS from the file: EPSG:7415
  bounds: {min: [90409, 435440], max: [91454, 436090]}
  resolution: [2, 2, 3]
  height: 24
limits:
  ceiling: {agl: 24}
start: {lat: 51.904077, lon: 4.449215, agl: 15}   # RD (90450, 435480)
goal: {x: 91400, y: 436050, agl: 15}
