corridor_add_test(io_test
  SOURCES
    scenario_reader_test.cc
  DEPENDS corridor::io)
# The scenario tests also check the private YAML helpers (src/io/yaml_fields.h) directly.
target_include_directories(io_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

corridor_add_test(plan_io_test
  SOURCES plan_io_test.cc
  DEPENDS corridor::io)

# Inputs the fuzzers of fuzz/ found (docs/reliability.md) and the fuzzers' seed corpora.
corridor_add_test(io_fuzz_regression_test
  SOURCES fuzz_regression_test.cc
  DEPENDS corridor::io)

# Issue 7 item 1: one table of hostile inputs per reader (scenario, plan, MovingAI), read from files.
corridor_add_test(io_hostile_input_test
  SOURCES hostile_input_test.cc
  DEPENDS corridor::io corridor::baseline)

# Issue 12: regular files only, size caps, atomic writes, no writing through links or over inputs.
corridor_add_test(io_files_test
  SOURCES files_test.cc
  DEPENDS corridor::core)

# Issue 12: random finite and extreme parameter values: a clear refusal, or finite plans that
# re-read and re-evaluate.
corridor_add_test(io_parameter_ranges_property_test
  SOURCES parameter_ranges_property_test.cc
  DEPENDS corridor::pipeline corridor::io)

# Issue 13: the city keys (map.source, crs, bounds, limits, lat/lon endpoints) on the shipped
# city files.
corridor_add_test(city_scenario_test
  SOURCES city_scenario_test.cc
  DEPENDS corridor::io)
