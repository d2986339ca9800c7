corridor_add_test(simulation_test
  SOURCES statistics_test.cc closed_loop_test.cc report_test.cc limits_test.cc determinism_test.cc
    simulated_guidance_test.cc
  DEPENDS corridor::report nlohmann_json::nlohmann_json)

# Opt-in, not registered with ctest: minutes of Monte Carlo behind docs/simulation.md.
#   cmake --build BUILD --target simulation_long_test && BUILD/tests/simulation/simulation_long_test
if(NOT TARGET corridor::report)  # CORRIDOR_BUILD_FIGURES=OFF
  return()
endif()
add_executable(simulation_long_test long_test.cc)
target_compile_options(simulation_long_test PRIVATE ${CORRIDOR_WARNINGS})
target_include_directories(simulation_long_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(simulation_long_test PRIVATE corridor::report GTest::gtest
  GTest::gtest_main)
target_compile_definitions(simulation_long_test PRIVATE
  CORRIDOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CORRIDOR_BINARY_DIR="${PROJECT_BINARY_DIR}")
