corridor_add_library(guidance
  SOURCES guidance_model.cc execution_model.cc
  DEPENDS corridor::navigation corridor::map)
corridor_add_guidance_mode_sources(corridor_guidance closed_loop)
