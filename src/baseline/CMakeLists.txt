corridor_add_library(baseline
  SOURCES voxel_grid.cc grid_astar.cc movingai.cc
  DEPENDS corridor::map corridor::core)
