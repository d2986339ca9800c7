corridor_add_library(core
  SOURCES modes.cc
  DEPENDS Eigen3::Eigen)
