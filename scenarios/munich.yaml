# munich: an OpenStreetMap extract (data/cities/munich_small.osm, osmnx test data,
# (c) OpenStreetMap contributors, ODbL 1.0): 34 building ways (32 rings), 9 with building:levels,
# none with a height tag.
#
# What it shows: buildings extruded from OSM footprints (levels x 3 m, else the default 10 m),
# in an east-north-up frame at the extract's south-west corner (OSM is WGS84: docs/formats.md), a
# ceiling at 20 m above the ground and a no-fly zone over the north-west, all in latitude and
# longitude. OSM has no terrain: the ground is flat and every height is above it.
name: munich
description: >-
  An OpenStreetMap extract (32 buildings, heights from levels or a default) in an ENU frame,
  with a ceiling and a no-fly zone written in WGS84. Data: (c) OpenStreetMap contributors,
  ODbL 1.0 (extract from the osmnx test data).

map:
  source: ../data/cities/munich_small.osm
  bounds: {min_lat_lon: [48.135, 10.068], max_lat_lon: [48.137, 10.071]}
  resolution: [2, 2, 3]
  height: 21
  default_building_height: 10   # OSM buildings with neither height nor levels
  level_height: 3
limits:
  ceiling: {agl: 21}
  no_fly:
    - {name: north-west, polygon_lat_lon: [[48.1362, 10.0680], [48.1370, 10.0680],
                                           [48.1370, 10.0690], [48.1362, 10.0690]],
       z_agl: [0, 100]}
start: {lat: 48.1352, lon: 10.0683, agl: 15}
goal: {lat: 48.1368, lon: 10.0706, agl: 15}
