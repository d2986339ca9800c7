# Files people and other programs read and write (docs/formats.md): scenarios (YAML, with their
# city keys) and plans (JSON). Above the search: a plan file is the search's result type.
corridor_add_library(io
  SOURCES
    scenario_reader.cc
    yaml_fields.cc
    city_map_reader.cc
    plan_io.cc
  DEPENDS corridor::problem corridor::search corridor::city corridor::geo yaml-cpp
          nlohmann_json::nlohmann_json)
