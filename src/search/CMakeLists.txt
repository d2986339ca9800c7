corridor_add_library(search
  SOURCES planner.cc path_evaluation.cc cost_to_go.cc
  DEPENDS corridor::problem corridor::guidance corridor::availability corridor::safety)
