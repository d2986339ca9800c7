# libFuzzer targets (CORRIDOR_FUZZ=ON with clang++; see docs/reliability.md and `make fuzz`).
# The top-level CMakeLists.txt already builds every library with -fsanitize=fuzzer-no-link and
# the sanitizers; only the fuzz executables link libFuzzer's main.
function(corridor_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${CORRIDOR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

corridor_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cc DEPENDS corridor::io)
corridor_add_fuzzer(fuzz_plan SOURCES fuzz_plan.cc DEPENDS corridor::io)
corridor_add_fuzzer(fuzz_cityjson SOURCES fuzz_cityjson.cc DEPENDS corridor::city)
corridor_add_fuzzer(fuzz_osm SOURCES fuzz_osm.cc DEPENDS corridor::city)
