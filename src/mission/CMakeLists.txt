# A plan placed on the Earth and written for autopilots, ground stations and GIS (docs/formats.md
# "Exports", docs/missions.md). PROJ converts projected CRSs and EGM96 heights; GeographicLib's
# LocalCartesian is the east-north-up frame.
corridor_add_library(mission
  SOURCES
    geo_frame.cc
    mission.cc
    qgc_writers.cc
    geo_writers.cc
    exports.cc
  DEPENDS corridor::core corridor::core Eigen3::Eigen nlohmann_json::nlohmann_json PROJ::proj
          PkgConfig::GEOGRAPHICLIB)
