# Monte Carlo flight of plans: the closed loop simulated run by run, the consistency of the
# execution models against it, collision rates against an uncertainty-blind baseline.
corridor_add_library(simulation
  SOURCES
    random.cc
    statistics.cc
    flight.cc
    simulator.cc
    shortest_safe_path.cc
    simulation_statistics.cc
    simulation_report.cc
    simulation_serialization.cc
    event_flight.cc
  DEPENDS corridor::pipeline corridor::io Threads::Threads nlohmann_json::nlohmann_json)
corridor_add_mode_sources(corridor_simulation sensor)
corridor_add_guidance_mode_sources(corridor_simulation simulated_guidance)

