# Google Benchmark targets are added by the modules they measure.

# corridor_add_benchmark(NAME SOURCES ... DEPENDS ...): a Google Benchmark binary in bench/.
function(corridor_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${CORRIDOR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark_main)
endfunction()

corridor_add_benchmark(safety_benchmark SOURCES safety_benchmark.cc DEPENDS corridor::safety)
corridor_add_benchmark(availability_benchmark SOURCES availability_benchmark.cc DEPENDS corridor::availability)
corridor_add_benchmark(edge_propagation_benchmark SOURCES edge_propagation_benchmark.cc DEPENDS corridor::guidance)
corridor_add_benchmark(grid_astar_benchmark SOURCES grid_astar_benchmark.cc DEPENDS corridor::baseline)
target_compile_definitions(grid_astar_benchmark PRIVATE CORRIDOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
corridor_add_benchmark(planner_benchmark SOURCES planner_benchmark.cc
  DEPENDS corridor::pipeline corridor::io corridor::baseline)
target_compile_definitions(planner_benchmark PRIVATE
  CORRIDOR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
corridor_add_benchmark(city_import_benchmark SOURCES city_import_benchmark.cc DEPENDS corridor::city)
target_compile_definitions(city_import_benchmark PRIVATE CORRIDOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
corridor_add_benchmark(replan_benchmark SOURCES replan_benchmark.cc
  DEPENDS corridor::pipeline corridor::io)
target_compile_definitions(replan_benchmark PRIVATE
  CORRIDOR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
corridor_add_benchmark(label_search_benchmark SOURCES label_search_benchmark.cc
  DEPENDS corridor::pipeline corridor::io)
target_compile_definitions(label_search_benchmark PRIVATE
  CORRIDOR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The scaling figure of docs/performance.md (not a benchmark: draws what scripts/scaling.sh measured).
if(CORRIDOR_BUILD_FIGURES)
  add_executable(scaling_figure scaling_figure.cc)
  target_compile_options(scaling_figure PRIVATE ${CORRIDOR_WARNINGS})
  target_link_libraries(scaling_figure PRIVATE PkgConfig::CAIRO)
endif()
