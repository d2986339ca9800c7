# The benchmark runner, its report and the PNG figures: built with CORRIDOR_BUILD_FIGURES (Cairo).
if(NOT CORRIDOR_BUILD_FIGURES)
  return()
endif()
corridor_add_library(report
  SOURCES drawing.cc figure_style.cc figure_legend.cc plan_figure.cc availability_figure.cc
          benchmark.cc benchmark_report.cc timing.cc city_figure.cc
          simulation_figure.cc
  DEPENDS corridor::pipeline corridor::io corridor::simulation corridor::baseline
    PkgConfig::CAIRO)
# The timing report names the build it measured (timing.h: MachineInfo::build_type).
set_source_files_properties(timing.cc PROPERTIES
  COMPILE_DEFINITIONS "CORRIDOR_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
