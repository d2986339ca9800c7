corridor_add_test(pipeline_replan_test
  SOURCES replan_test.cc observation_test.cc
  DEPENDS corridor::pipeline corridor::plan_io corridor::io corridor::simulation)
