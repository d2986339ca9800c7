corridor_add_test(geo_test
  SOURCES geo_test.cc
  DEPENDS corridor::geo)
