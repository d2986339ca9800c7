# A plan placed on the Earth and written for autopilots, ground stations and GIS (docs/formats.md
# "Exports", docs/missions.md). The local frame is geo's GeoFrame; PROJ gives the EGM96 heights.
corridor_add_library(mission
  SOURCES
    geo_frame.cc
    mission.cc
    qgc_writers.cc
    geo_writers.cc
    exports.cc
  DEPENDS corridor::core corridor::geo Eigen3::Eigen nlohmann_json::nlohmann_json PROJ::proj)
