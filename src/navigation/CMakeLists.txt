corridor_add_library(navigation
  SOURCES navigation_model.cc
  DEPENDS corridor::core)
