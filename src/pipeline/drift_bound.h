// The event-aware cost-to-go of a replan (issue 18, docs/replanning.md "A bound that knows the
// event"): a lower bound on the cost from every node to the goal that knows which nodes the
// observations left with INS alone, so that the exact search from K stops expanding the region
// where only dead reckoning is left, and a replan whose every route needs more INS drift than the
// passages allow is answered no_path at once.
//
// Why it is a bound. The modes of an edge are those of its end node (docs/model.md section 3),
// so every edge into an *INS-only* node (the run's navigation modes available there: INS alone;
// no wall in range for wall following) is flown INS-only under waypoint tracking. Under the joint
// execution model that edge maps the joint covariance J of [e; x~] by a fixed congruence plus
// the edge's noise, J' = T J T^T + Q (docs/performance.md, the run transfers), which keeps the
// Loewner order; so the last d edges of a path, all into INS-only nodes, leave at least the
// covariance they produce from J = 0, whatever came before. A node whose INS-only chains from any
// other node (or from K) are at least d edges long has E_X >= sigma2(d) I, sigma2(d) the smallest
// eigenvalue of that E_X over every sequence of d lattice moves (bounded below by induction
// over the moves' durations, drift_bound.cc). Every augmented ellipsoid
// contains S + 4 E_X (docs/model.md section 6), so the node's shapes are at least
// L_d = S + 4 sigma2(d) I: the edge cost, non-decreasing in both shapes (safety/cost.h), is at
// least its cost between the two ends' L, and a node where L_d is not posable holds no state. A
// backward Dijkstra from the goal with those edge floors is admissible and consistent; its
// maximum with the S-only table (search/cost_to_go.h) is the replan's heuristic. The search's
// labels, and so its plan, are the plain search's: a consistent heuristic changes only which
// states are expanded before the goal (tested: tests/pipeline/drift_bound_test.cc).
//
// Where it does not apply (nullopt: the replan keeps the S-only table): the `paper` execution
// model (its Euler step of E is not a congruence), the bias-state filter, guidance modes beyond
// waypoint and wall following, a run without INS, or moves of equal duration whose INS transfers
// differ (then the duration classes below would not cover every sequence).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/search/planning_context.h"

namespace corridor::internal {

// The chains are followed this many edges deep; a longer chain uses the floor of this many.
inline constexpr int kDriftDepth = 32;

struct DriftBound {
  // The table; none when no node is blocked (the S-only table then serves: the edge floors alone
  // change too little to pay for the Dijkstra).
  std::optional<CostToGo> table;
  std::vector<double> sigma2_m2;  // sigma2(d), d = 0 .. kDriftDepth (sigma2(0) = 0)
  std::size_t ins_only_nodes = 0;
  std::size_t blocked_nodes = 0;  // INS-only nodes where L_d is not posable
};

// `context` is the replan's (edited availability maps, start at K, the S-only table); `modes` the
// run's (already intersected with the vehicle's).
std::optional<DriftBound> drift_bound(const PlanningContext& context, const ModeSet& modes,
                                      ExecutionModelKind execution_model);

}  // namespace corridor::internal
