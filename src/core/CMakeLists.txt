corridor_add_library(core
  SOURCES modes.cc stop.cc text.cc files.cc
  DEPENDS Eigen3::Eigen)
target_sources(corridor_core PRIVATE mode_descriptor.cc)
corridor_add_mode_sources(corridor_core descriptor)
corridor_add_guidance_mode_sources(corridor_core descriptor)
