corridor_add_library(pipeline
  SOURCES planning_session.cc
  DEPENDS corridor::smoothing corridor::search)
