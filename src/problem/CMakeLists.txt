# The planning problem (corridor/problem/): the scenario as plain values, its parameter ranges and
# `validate`, the labelled map it builds. Below the search, above the modules whose parameters it
# holds; no file format (the readers are corridor::io).
corridor_add_library(problem
  SOURCES scenario.cc city_map.cc
  DEPENDS corridor::availability corridor::navigation corridor::guidance corridor::map
          corridor::city corridor::geo)
