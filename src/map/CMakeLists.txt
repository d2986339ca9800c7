corridor_add_library(map
  SOURCES lattice.cc
  DEPENDS corridor::core)
