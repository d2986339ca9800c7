corridor_add_test(cityjson_test
  SOURCES cityjson_test.cc
  DEPENDS corridor::city)
