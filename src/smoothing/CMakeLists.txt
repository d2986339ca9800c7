corridor_add_library(smoothing
  SOURCES smoother.cc
  DEPENDS corridor::search)
