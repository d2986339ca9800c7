corridor_add_library(core
  SOURCES modes.cc text.cc
  DEPENDS Eigen3::Eigen)
