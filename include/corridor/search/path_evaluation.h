// Re-evaluation of a path from scratch: propagate P and E along it with the scenario's models and
// check every edge the way the planner must have (docs/model.md sections 3 to 7).
//
// This is the planner's independent witness: the smoother uses it for every shortcut it tries,
// tests use it on plan files, and later commands (simulation, export) trust a plan only after it.
// An edge between 26-neighbours needs its modes available at its end node; a longer segment
// (after smoothing) needs them at every lattice node it passes near (points at most half a
// resolution apart, rounded to the nearest node), other than its start (docs/model.md section 9).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/plan.h"
#include "corridor/search/planning_context.h"

namespace corridor {

// One node of a path and the modes of the edge into it (ignored for the first node).
struct PathStep {
  NodeIndex node;
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
};

// Lattice nodes that a segment from `a` to `b` passes near, in order, without `a`'s own node.
std::vector<NodeIndex> nodes_near_segment(const LatticeGeometry& geometry, const NodeIndex& a,
                                          const NodeIndex& b);

// True when a and b are distinct 26-neighbours.
bool are_neighbours(const NodeIndex& a, const NodeIndex& b);

// Why the modes of `to` may not be flown on the segment from `from` to `to` (outside the map,
// through an occupied node, a mode unavailable, no wall to follow); empty when they may.
std::string segment_availability_problem(const PlanningContext& context, const PathStep& from,
                                         const PathStep& to);

struct PathEvaluation {
  PlanPath path;                // nodes with t, P, E, modes and walls; cost and length
  bool valid = false;           // every check passed
  std::string problem;          // the first check that failed, for a person
  std::size_t failed_edge = 0;  // index of the edge (into node failed_edge + 1) that failed
  // With PathEvaluationOptions::collision_risk: the collision-probability bound of each edge
  // flown (edge k leads into node k + 1; search/risk.h) and their sum.
  std::vector<double> risk_per_edge;
  double risk_bound = 0.0;
};

struct PathEvaluationOptions {
  // Also bound the probability that a flight of the path touches an obstacle (search/risk.h),
  // from every edge's sub-steps traced on a copy of its belief (the path's own numbers keep
  // their bits); slower.
  bool collision_risk = false;
};

// Propagates from the scenario's initial belief along `steps` and checks each edge. Stops at the
// first failure (the returned path holds the nodes up to it).
PathEvaluation evaluate_path(const PlanningContext& context, std::span<const PathStep> steps,
                             ExecutionModelKind execution_model,
                             const PathEvaluationOptions& options = {});

// The steps of a plan path (positions are re-derived from the indices).
std::vector<PathStep> steps_of(const PlanPath& path);

}  // namespace corridor
