corridor_add_test(search_test
  SOURCES planner_test.cc
  DEPENDS corridor::pipeline corridor::io)

# The open list is private to the module (src/search/open_list.h); its order is what makes the
# plans the same as with one heap, so it is tested against one directly.
corridor_add_test(search_open_list_test
  SOURCES open_list_test.cc
  DEPENDS corridor::core)
target_include_directories(search_open_list_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

corridor_add_test(search_suboptimality_test
  SOURCES suboptimality_test.cc
  DEPENDS corridor::pipeline corridor::io)

corridor_add_test(search_limits_test
  SOURCES limits_test.cc
  DEPENDS corridor::pipeline corridor::io)
corridor_add_test(search_pareto_test
  SOURCES pareto_test.cc
  DEPENDS corridor::pipeline corridor::io)

corridor_add_test(search_risk_test
  SOURCES risk_test.cc
  DEPENDS corridor::pipeline corridor::io corridor::simulation)

corridor_add_test(search_setup_stop_test
  SOURCES setup_stop_test.cc
  DEPENDS corridor::pipeline corridor::io)
