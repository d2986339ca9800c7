// The navigation and guidance strategy planner: A* over (node, navigation mode, guidance mode)
// with uncertainty propagated along every edge (paper section V.E, docs/model.md section 8).
//
// Each search state is a lattice node with the pair of modes of the edge into it; it has up to
// 26 x 4 x 2 = 208 successors, limited to the run's mode set and to the modes available at the
// successor. An edge is kept only when it is traversable under the propagated flown-path
// covariance E; its cost is the volume of the uncertainty tube. As in the paper, each state
// keeps the single best label (cost, P, E) found so far; the result is therefore the paper's
// planner, which is optimal only when cost-to-come fully orders the beliefs.
//
// Outcomes are values: a `SearchResult` whose status is found, no_path (with a reason a person can
// act on) or budget_exceeded (with the path to the state closest to the goal). Ties in the open
// list are broken by (f, h, state id), so the same input always gives the same plan.
//
// Thread safety: `solve` is const and may run concurrently on the same planner.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "corridor/core/modes.h"
#include "corridor/core/progress.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/plan.h"
#include "corridor/search/planning_context.h"

namespace corridor {

// How many labels a state keeps (docs/model.md sections 8 and 8a, "Multi-label search").
//  - kSingle: the paper's search, the cheapest label per state (the default).
//  - kPareto: every label no other label at its state dominates: cost no higher, accumulated
//    risk no higher, and the joint covariance [P C^T; C E] no larger in the positive
//    semidefinite order (RRBT's partial order); optimal under the model's monotonicity.
enum class SearchKind { kSingle, kPareto };
std::string_view to_string(SearchKind kind);  // "single", "pareto"
std::optional<SearchKind> parse_search_kind(std::string_view name);

// The tolerance of the semidefinite order: B - A counts as positive semidefinite when
// B - A + kDominanceTolerance * max|B_ij| I has a Cholesky factor, so rounding in two equal
// beliefs reached along different paths cannot keep both.
inline constexpr double kDominanceTolerance = 1e-9;

struct PlannerOptions {
  ModeSet modes = ModeSet::all();  // intersected with the vehicle's modes of the scenario
  ExecutionModelKind execution_model = ExecutionModelKind::kJoint;
  std::uint64_t max_expansions = 0;      // 0: no limit
  double time_limit_s = 0.0;             // 0: no limit (wall clock)
  std::uint64_t memory_limit_bytes = 0;  // 0: no limit (search labels and open list)
  bool smooth = true;                    // run the Theta*-like post-processing (pipeline)
  // Bounded-suboptimal search (weighted A*, issue 16): keys are g + w h with the consistent
  // heuristic h, so the path found costs at most w times what the exact search (w = 1, the
  // default) finds on the same graph, for far fewer expansions on large maps. w >= 1; the plan
  // records it (PlanStats::suboptimality).
  double suboptimality = 1.0;
  // Prune every label and lazy move whose g + h is at least this (an incumbent's cost: the
  // anytime replan of pipeline/replan.h, whose later passes only look for a cheaper plan).
  // Infinity (the default): no pruning, the search as without it.
  double cost_bound = std::numeric_limits<double>::infinity();
  SearchKind search = SearchKind::kSingle;
  // Pareto search only: a label is also dropped when another at its state has a covariance no
  // larger and a cost at most (1 + epsilon) times its own (epsilon-dominance). 0: exact. The
  // plan then costs at most (1 + epsilon)^k times the exact optimum, k the edges of the optimal
  // path (docs/model.md); it bounds the labels per state on large maps.
  double pareto_epsilon = 0.0;
  // Pareto search only: at most this many labels per state (0: no cap). A full state keeps its
  // K cheapest non-dominated labels: a cheaper newcomer evicts the costliest open one, and a
  // move whose cost floor is above a full state's costliest label is not propagated there. K = 1
  // is the single-label search; the search is exact (under docs/model.md section 8a's
  // hypothesis) only when no state reached the cap (PlanStats::max_labels_per_state below it).
  // The default 3 keeps the search within about 3 x the single-label search's time (docs/risk.md).
  std::uint32_t pareto_max_labels = 3;
  // Chance constraint (docs/risk.md): when set (0 < R < 1), a label is kept only while the
  // bound of docs/model.md on the probability that the flight so far touches an obstacle is at
  // most R. The paper's 2-sigma traversability test still applies. nullopt: the paper's test only.
  std::optional<double> risk;
  const std::atomic<bool>* cancel = nullptr;  // set to true to stop (treated as a budget)
  // Called every 4096 expansions with stage "search" (core/progress.h); changes nothing.
  ProgressCallback progress;

  // Refuses options no search can run with, naming the option: a suboptimality that is not a
  // finite factor >= 1, a negative or non-finite time limit. StrategyPlanner::solve calls it
  // (reason kInvalidOptions); callers may call it first.
  Status validate() const;
};

// The words a budget stop's message starts with ("memory limit of 64 MiB reached", "interrupted"),
// for the limit of `options` that `reason` names; empty for a reason that is not a budget of the
// search. The message goes on with the expansions and the closest state reached.
std::string budget_words(PlanReason reason, const PlannerOptions& options);

struct SearchResult {
  PlanStatus status = PlanStatus::kNoPath;
  PlanReason reason = PlanReason::kSearchExhausted;
  std::string message;         // why, when not found
  ModeSet modes;               // the modes searched: the run's set within the vehicle's
  std::vector<PathStep> path;  // start to goal (found), or to the closest state (budget)
  PlanStats stats;
  // The largest key g + w h popped from the open list. The keys come out in non-decreasing order
  // (consistent h), so with w = 1 every path the search had not yet found when it stopped costs
  // at least this: a lower bound on the exact search's cost, for an anytime search's factor.
  double key_reached = 0.0;
};

class StrategyPlanner {
 public:
  explicit StrategyPlanner(const PlanningContext& context) : context_(context) {}

  SearchResult solve(const PlannerOptions& options) const;

 private:
  const PlanningContext& context_;
};

}  // namespace corridor
