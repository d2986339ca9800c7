corridor_add_library(city
  SOURCES city_model.cc cityjson.cc shell_check.cc voxelize.cc
  DEPENDS corridor::map nlohmann_json::nlohmann_json)
