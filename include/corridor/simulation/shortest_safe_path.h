// The uncertainty-blind baseline of the collision comparison: the shortest lattice path for a
// vehicle that assumes it flies exactly where it is told (fixed safety distance only, as if GPS/INS
// were available everywhere), then flown the way a real vehicle would fly it: GPS/INS where GPS is
// available, INS-only elsewhere, waypoint guidance.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"

namespace corridor {

struct ShortestPath {
  std::vector<NodeIndex> nodes;  // start to goal
  double length_m = 0.0;
  std::uint64_t expanded = 0;
};

// A* over the 26-connected lattice from the scenario's start node to its goal node: nodes posable
// with the safety ellipsoid S alone, edges traversable with S alone (the context's safety test,
// whose answers are the exact test's), cost the Euclidean length, heuristic the straight-line
// distance (admissible and consistent). Ties: smaller f, then smaller node id, so the same map
// gives the same path. kNotPosable when start or goal is not posable with S, kNoPath when the goal
// cannot be reached.
Result<ShortestPath> shortest_safe_path(const PlanningContext& context);

// The steps a real vehicle would fly along `nodes`: on each edge, GPS/INS when GPS is available at
// its end node, INS-only otherwise; waypoint guidance.
std::vector<PathStep> baseline_steps(const PlanningContext& context,
                                     const std::vector<NodeIndex>& nodes);

}  // namespace corridor
