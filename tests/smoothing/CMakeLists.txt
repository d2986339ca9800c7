corridor_add_test(smoothing_test
  SOURCES smoother_test.cc
  DEPENDS corridor::pipeline)
