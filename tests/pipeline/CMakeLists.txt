# SessionOptions: injected safety test and cost objective, validate, create (issue 15).
corridor_add_test(pipeline_test
  SOURCES session_options_test.cc
  DEPENDS corridor::pipeline)

corridor_add_test(pipeline_replan_test
  SOURCES replan_test.cc observation_test.cc
  DEPENDS corridor::pipeline corridor::io corridor::simulation)
