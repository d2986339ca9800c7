// The event-aware cost-to-go of a replan (issue 18, docs/replanning.md "A bound that knows the
// event"): the S-only table of search/cost_to_go.h without the nodes where, after the
// observations, no belief can be, and without every node they cut off from the goal. A replan
// whose goal, or every route to it, lies past what INS alone can reach is then answered no_path
// after one expansion instead of a search of the whole reachable belief space.
//
// Why those nodes hold no state. The modes of an edge are those of its end node (docs/model.md
// section 3), so every edge into an *INS-only* node (of the run's navigation modes only INS is
// available there, and no wall is in range for wall following) is flown INS-only under waypoint
// tracking. Under the joint execution model such an edge maps the joint covariance J of
// [e; x~] by a fixed congruence plus the edge's noise, J' = T J T^T + Q (the run transfers of
// docs/performance.md, tabled by the move's duration), which keeps the Loewner order; so the last
// d edges of a path, all into INS-only nodes, leave at least what they produce from J = 0,
// whatever came before. At a node whose chains of INS-only nodes from any other node (or from K)
// are at least d edges long, E_X >= sigma2(d) I, sigma2(d) a lower bound on the smallest
// eigenvalue of that E_X over every sequence of d lattice moves (an induction over the moves'
// durations, drift_bound.cc). Every augmented ellipsoid contains S + 4 E_X (docs/model.md
// section 6), so where S + 4 sigma2(d) I is not posable no belief is: the node is blocked. The
// table is infinite there and wherever the goal is cut off by blocked nodes (a flood over the
// lattice's moves, a relaxation of the search's edges), and the S-only table elsewhere: still
// admissible and consistent, so the search's labels, and its plan, are the plain replan's; only
// the states it expands change (tests/pipeline/drift_bound_test.cc).
//
// Where it does not apply (nullopt: the replan keeps the S-only table): the `paper` execution
// model (its Euler step of E is not a congruence), the bias-state filter, guidance modes beyond
// waypoint and wall following, a run without INS or waypoint tracking, moves of one duration
// whose INS transfers differ. When no node is blocked the table is not built (`table` empty).
#pragma once

#include <cstdint>
#include <limits>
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
  std::optional<CostToGo> table;  // none when no node is blocked: the S-only table serves
  // sigma2(d), m^2, d = 0 .. the deepest chain found (at most kDriftDepth); sigma2(0) = 0.
  std::vector<double> sigma2_m2;
  std::size_t ins_only_nodes = 0;
  std::size_t blocked_nodes = 0;  // INS-only nodes where S + 4 sigma2(d) I is not posable
};

// `context` is the replan's (edited availability maps, start at K, the S-only table); `modes` the
// run's (already intersected with the vehicle's). Past `stop_at_ms` (pipeline clock, clock.h; a
// replan's deadline) it stops and returns nullopt: the S-only table, which is always admissible.
std::optional<DriftBound> drift_bound(const PlanningContext& context, const ModeSet& modes,
                                      ExecutionModelKind execution_model,
                                      double stop_at_ms = std::numeric_limits<double>::infinity());

}  // namespace corridor::internal
