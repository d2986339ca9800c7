corridor_add_test(cityjson_test
  SOURCES cityjson_test.cc
  DEPENDS corridor::city)
corridor_add_test(city_voxelize_test
  SOURCES voxelize_test.cc
  DEPENDS corridor::city)
corridor_add_test(city_walls_test
  SOURCES walls_test.cc
  DEPENDS corridor::city corridor::availability)

# OpenStreetMap and OctoMap readers (the test queries the octree itself, independently).
find_package(octomap REQUIRED CONFIG)
corridor_add_test(osm_octomap_test
  SOURCES osm_octomap_test.cc
  DEPENDS corridor::city)
target_include_directories(osm_octomap_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(osm_octomap_test PRIVATE ${OCTOMAP_LIBRARIES})
