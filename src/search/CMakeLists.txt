corridor_add_library(search
  SOURCES planner.cc path_evaluation.cc cost_to_go.cc start_state.cc label_search.cc risk.cc
  DEPENDS corridor::problem corridor::guidance corridor::availability corridor::safety)
