# SessionOptions: injected safety test and cost objective, validate, create (issue 15).
corridor_add_test(pipeline_test
  SOURCES session_options_test.cc
  DEPENDS corridor::pipeline)
