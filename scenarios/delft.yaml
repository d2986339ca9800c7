# delft: Delft's centre from its CityJSON LoD1 model (160 block buildings plus roads, land use,
# plant cover, water, bridges and generic objects; data/cities/delft.json, cjio test data, MIT),
# RD New + NAP heights (EPSG:7415 in the file).
#
# What it shows: a LoD1 city with its non-building objects: trees and bridges are obstacles
# labelled other (no wall following along them), roads and land use give the ground height.
# The crossing goes over the built block from south-west to north-east at 15 m above the ground
# (12 m left no room under the cells of the ground, docs/cities.md);
# the blocks are at most 8 m high, so GPS is rarely shadowed and the plan is mostly GPS
# waypoints with the blocks as obstacles to keep the safety distance from.
# Start and goal are written in the source CRS (RD New x, y), heights above the ground.
name: delft
description: >-
  Delft (CityJSON LoD1, 160 buildings with trees, bridges and roads): a crossing of the built
  block written in RD New coordinates. Data: cjio test data delft.json (cityjson/cjio), MIT.

map:
  source: ../data/cities/delft.json
  resolution: [4, 4, 3]
  height: 24
start: {x: 84856, y: 447443, agl: 15}
goal: {x: 85086, y: 447623, agl: 15}
