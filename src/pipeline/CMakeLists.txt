corridor_add_library(pipeline
  SOURCES planning_session.cc observation.cc replan.cc contingency.cc drift_bound.cc
  DEPENDS corridor::smoothing corridor::search nlohmann_json::nlohmann_json)
