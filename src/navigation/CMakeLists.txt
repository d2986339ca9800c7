corridor_add_library(navigation
  SOURCES navigation_model.cc
  DEPENDS corridor::core)
corridor_add_mode_sources(corridor_navigation measurement)
