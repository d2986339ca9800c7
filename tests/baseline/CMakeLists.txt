corridor_add_test(baseline_test
  SOURCES grid_astar_test.cc movingai_test.cc
  DEPENDS corridor::baseline)
