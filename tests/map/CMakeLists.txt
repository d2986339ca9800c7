corridor_add_test(map_test
  SOURCES lattice_test.cc
  DEPENDS corridor::map)
