// Readers of the MovingAI 3D benchmark's files (Brewer and Sturtevant, "Benchmarks for
// Pathfinding in 3D Voxel Space", SoCS 2018).
//
// A map (.3dmap) is the header line `voxel X Y Z` followed by one line `x y z` per blocked voxel
// (0 <= x < X, ...). A scenario (.3dscen) is `version 1`, then the map's file name, then one
// problem per line: `sx sy sz gx gy gz optimal_cost ratio`. Blank lines are ignored, a trailing
// carriage return is stripped, fields are separated by spaces or tabs.
//
// Every defect is one error naming the file, the line and what was expected there: missing or
// garbled header, wrong field count, non-numeric or out-of-range values, too large a map, a
// problem whose start or goal lies outside the map or on a blocked voxel.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "corridor/baseline/voxel_grid.h"
#include "corridor/core/result.h"

namespace corridor::baseline {

struct MovingAiProblem {
  NodeIndex start;
  NodeIndex goal;
  double optimal_cost = 0.0;  // voxel units, as published
  double ratio = 0.0;         // optimal_cost over the heuristic, as published (not used)
  int line = 0;               // in the scenario file, for messages
};

struct MovingAiScenario {
  std::string map_name;  // the second line: the map's file name
  std::vector<MovingAiProblem> problems;
};

// `source` names the text in messages (usually the file name).
Result<VoxelGrid> parse_movingai_map(std::string_view text, const std::string& source,
                                     std::uint64_t max_voxels = kMaxVoxels);
Result<VoxelGrid> read_movingai_map(const std::string& path, std::uint64_t max_voxels = kMaxVoxels);

// Every problem's start and goal must be free voxels of `grid`.
Result<MovingAiScenario> parse_movingai_scenario(std::string_view text, const std::string& source,
                                                 const VoxelGrid& grid);
Result<MovingAiScenario> read_movingai_scenario(const std::string& path, const VoxelGrid& grid);

}  // namespace corridor::baseline
