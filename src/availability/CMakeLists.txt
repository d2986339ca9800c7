corridor_add_library(availability
  SOURCES availability_maps.cc sky_view.cc optical_flow.cc landmark.cc walls.cc
    availability_events.cc
  DEPENDS corridor::map Threads::Threads)
corridor_add_mode_sources(corridor_availability availability)
corridor_add_guidance_mode_sources(corridor_availability availability)
