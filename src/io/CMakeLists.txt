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
# The former plan-file library, now part of corridor::io; the old name is kept for code being
# merged onto this layout (use corridor::io).
add_library(corridor::plan_io ALIAS corridor_io)
