// A tight admissible heuristic: the cost to the goal with no uncertainty at all.
//
// Every augmented ellipsoid contains the safety ellipsoid S, so every edge costs at least the
// tube volume of S alone along it, and every path the planner can fly passes only nodes where S
// alone fits. One backward Dijkstra from the goal over those nodes, with the 26 per-direction
// tube volumes of S as edge costs (the swept test is left out: a relaxation, so still a lower
// bound), gives a heuristic that is admissible and consistent and, unlike the straight-line
// bound, knows about buildings: detours cost it nothing to foresee.
//
// Requires a cost objective whose edge cost depends only on the edge's displacement and the two
// shapes (true of the tube volume). Thread safety: immutable after `compute`.
#pragma once

#include <limits>
#include <vector>

#include "corridor/core/stop.h"
#include "corridor/map/lattice.h"
#include "corridor/search/planning_context.h"

namespace corridor {

class CostToGo {
 public:
  // `stop` is polled every 4096 nodes settled; a stopped table is all zeros (admissible, if
  // useless), and the caller must not plan with it (check stop->stopped()).
  static CostToGo compute(const PlanningContext& context, NodeId goal,
                          const StopCondition* stop = nullptr);
  // A table computed elsewhere (one lower bound per node of the lattice, +infinity where the goal
  // cannot be reached): a tighter bound for a special case, such as a replan's after an event
  // (pipeline/replan.h). The caller answers for it being admissible and consistent.
  static CostToGo from_table(std::vector<double> cost, NodeId goal);

  // Lower bound (m^3) of the cost from `node` to the goal; +infinity when even S alone cannot
  // reach the goal from there.
  double at(NodeId node) const { return cost_[node]; }
  NodeId goal() const { return goal_; }
  std::size_t bytes() const { return cost_.size() * sizeof(double); }

 private:
  std::vector<double> cost_;
  NodeId goal_ = 0;
};

}  // namespace corridor
