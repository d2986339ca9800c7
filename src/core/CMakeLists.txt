corridor_add_library(core
  SOURCES modes.cc stop.cc text.cc
  DEPENDS Eigen3::Eigen)
