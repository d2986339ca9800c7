corridor_add_library(report
  SOURCES drawing.cc figures.cc benchmark.cc benchmark_report.cc
  DEPENDS corridor::pipeline corridor::plan_io corridor::simulation PkgConfig::CAIRO)
