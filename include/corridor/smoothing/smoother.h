// Post-processing of a lattice path into sparse waypoints: the Theta*-like shortcutting of the
// paper's section V.F (docs/model.md section 9).
//
// Walking the raw path, a node is dropped whenever the straight segment from the last kept node
// to the node after it can be flown with one pair of modes available all along it, and is
// traversable with P and E re-propagated from the last kept node. Two guards go beyond the
// paper: the rest of the raw path must still fly from the belief the shortcut arrives with (so
// the greedy walk never strands itself), and from each kept node the farthest shortcut is taken
// only if it costs at most `step_cost_tolerance` more than the cheapest one, the total never
// rising more than `max_cost_increase` above the raw path's (a long segment's tube interpolates
// its cross-section linearly, so it can cost slightly more than the lattice path it replaces).
// Every shortcut is checked by `evaluate_path`'s rules, so the smoothed path never holds a segment
// that those checks reject; when no valid continuation exists the raw path is returned.
#pragma once

#include <optional>

#include "corridor/guidance/execution_model.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"

namespace corridor {

struct SmoothingOptions {
  double max_cost_increase = 0.01;     // total, relative to the raw path's cost
  double step_cost_tolerance = 0.001;  // per kept node, relative to the raw path's cost
  // Under a chance constraint (`--risk R`): a shortcut is kept only when the whole path it
  // leads to (the kept nodes, the shortcut, the raw rest) keeps its collision-probability bound
  // (search/risk.h) within R; the mode pair of a shortcut is then chosen among every pair that
  // flies it, not only the cheapest (near the ground a cheaper GPS leg can be riskier than the
  // optical flow the search chose). Without a limit the smoother is the paper's.
  std::optional<double> risk_limit;
};

struct SmoothingResult {
  std::vector<PathStep> steps;
  PathEvaluation evaluation;  // of `steps`, from the start
  std::size_t shortcuts = 0;  // nodes dropped
  std::string fallback;       // why the raw path was kept unchanged, when it was
};

SmoothingResult smooth_path(const PlanningContext& context, std::span<const PathStep> raw,
                            const ModeSet& modes, ExecutionModelKind execution_model,
                            const SmoothingOptions& options = {});

}  // namespace corridor
