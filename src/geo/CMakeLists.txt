# Georeferencing (docs/formats.md, "City maps and georeferenced scenarios"): CRS names and conversions
# through PROJ, the local frame (CRS axes or east-north-up through GeographicLib).

corridor_add_library(geo
  SOURCES crs.cc geo_frame.cc
  DEPENDS corridor::core PROJ::proj)
target_link_libraries(corridor_geo PRIVATE PkgConfig::GEOGRAPHICLIB)
