corridor_add_test(search_test
  SOURCES planner_test.cc
  DEPENDS corridor::pipeline corridor::plan_io)
