# Georeferencing (FORMATS.md, "City maps and georeferenced scenarios"): CRS names and conversions
# through PROJ, the local frame (CRS axes or east-north-up through GeographicLib).
find_package(PROJ REQUIRED CONFIG)
# Debian's libgeographiclib-dev ships FindGeographicLib.cmake outside CMake's module path and no
# package configuration: find the library and its headers directly.
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib Geographic REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION ${GEOGRAPHICLIB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${GEOGRAPHICLIB_INCLUDE_DIR})
endif()

corridor_add_library(geo
  SOURCES crs.cc geo_frame.cc
  DEPENDS corridor::core PROJ::proj)
target_link_libraries(corridor_geo PRIVATE GeographicLib::GeographicLib)
