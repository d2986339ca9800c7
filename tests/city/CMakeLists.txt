corridor_add_test(cityjson_test
  SOURCES cityjson_test.cc
  DEPENDS corridor::city)
corridor_add_test(city_voxelize_test
  SOURCES voxelize_test.cc
  DEPENDS corridor::city)
corridor_add_test(city_walls_test
  SOURCES walls_test.cc
  DEPENDS corridor::city corridor::availability)
