corridor_add_library(core
  SOURCES modes.cc text.cc files.cc
  DEPENDS Eigen3::Eigen)
target_sources(corridor_core PRIVATE mode_descriptor.cc)
corridor_add_mode_sources(corridor_core descriptor)
# The safe file layer (corridor/core/files.h) was the library corridor::files; the old name is
# kept for code being merged onto this layout (use corridor::core).
add_library(corridor::files ALIAS corridor_core)
