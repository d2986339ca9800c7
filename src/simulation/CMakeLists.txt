# Monte Carlo flight of plans: the closed loop simulated run by run, the consistency of the
# execution models against it, collision rates against an uncertainty-blind baseline.
corridor_add_library(simulation
  SOURCES
    random.cc
    statistics.cc
    flight.cc
    simulator.cc
    shortest_safe_path.cc
    simulation_report.cc
    event_flight.cc
  DEPENDS corridor::pipeline corridor::plan_io Threads::Threads nlohmann_json::nlohmann_json)
corridor_add_mode_sources(corridor_simulation sensor)

# Its figures and the report writer (JSON, Markdown and PNG): apart, so that corridor::report may
# depend on corridor::simulation without a cycle.
if(CORRIDOR_BUILD_FIGURES)
  corridor_add_library(simulation_figures
    SOURCES simulation_figure.cc
    DEPENDS corridor::simulation corridor::report)
endif()
