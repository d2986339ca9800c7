corridor_add_test(report_test
  SOURCES figures_test.cc benchmark_test.cc
  DEPENDS corridor::report corridor::pipeline corridor::io)

corridor_add_test(experiment_test
  SOURCES experiment_test.cc
  DEPENDS corridor::pipeline corridor::io)

corridor_add_test(timing_test
  SOURCES timing_test.cc
  DEPENDS corridor::report)

corridor_add_test(progress_test
  SOURCES progress_test.cc
  DEPENDS corridor::report)
