# Files people and other programs read and write (FORMATS.md): scenarios (YAML) and plans (JSON).
corridor_add_library(io
  SOURCES
    scenario_reader.cc
    yaml_fields.cc
    city_map_reader.cc
  DEPENDS corridor::core corridor::map corridor::city corridor::geo yaml-cpp)

# Plan files: a separate library because a plan is the search's result type (search/plan.h is
# header-only), while the search itself reads scenarios through corridor::io.
corridor_add_library(plan_io
  SOURCES plan_io.cc
  DEPENDS corridor::core nlohmann_json::nlohmann_json)
