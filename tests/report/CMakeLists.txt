corridor_add_test(report_test
  SOURCES figures_test.cc
  DEPENDS corridor::report)
