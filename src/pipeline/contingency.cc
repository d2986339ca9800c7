#include "corridor/pipeline/contingency.h"

#include <algorithm>

#include "corridor/safety/safety.h"
#include "corridor/search/start_state.h"

namespace corridor {
namespace {

// An INS-only descent this long is a fallback even when it cannot reach the approach height: the
// time an autopilot's failsafe needs to take over (hold on barometer and rangefinder, land).
constexpr double kFallbackDescentS = 3.0;

// The column below `top` down to the landing approach: the lowest node above which the safety
// ellipsoid S alone still clears everything below (empty when `top` is occupied; `top` alone
// when the node below it is already too low).
std::vector<PathStep> descent(const PlanningContext& context, const NodeIndex& top) {
  std::vector<PathStep> steps;
  const LatticeGeometry& g = context.geometry();
  if (!g.contains(top) || context.map.occupied(g.id(top))) return steps;
  const Mat3 S = safety_shape(context.scenario.vehicle.safety_distance);
  steps.push_back({top, NavigationMode::kIns, GuidanceMode::kWaypoint});
  for (NodeIndex n{top.i, top.j, top.k - 1};
       n.k >= 0 && !context.map.occupied(g.id(n)) && context.safety.posable(g.position(n), S);
       --n.k) {
    steps.push_back({n, NavigationMode::kIns, GuidanceMode::kWaypoint});
  }
  return steps;
}

}  // namespace

std::vector<bool> fallback_nodes(const PlanningContext& context, const PlanPath& path,
                                 ExecutionModelKind execution_model) {
  std::vector<bool> out(path.nodes.size(), false);
  const std::vector<PathStep> steps = steps_of(path);
  const std::vector<StartState> beliefs = beliefs_along(context, steps, execution_model);
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    const std::vector<PathStep> down = descent(context, beliefs[i].node);
    if (down.empty()) continue;
    PlanningContext at = context;
    at.start = &beliefs[i];
    const PathEvaluation flown = evaluate_path(at, down, execution_model);
    // Clear edges before the first that is not (all of them when valid).
    const std::size_t clear = flown.valid ? down.size() - 1 : flown.failed_edge;
    const double clear_s =
        double(clear) * context.geometry().resolution.z() / context.scenario.vehicle.speed;
    const bool reached = flown.valid;
    out[i] = reached || (clear > 0 && clear_s >= kFallbackDescentS);
  }
  return out;
}

double fallback_share(const std::vector<bool>& fallback) {
  if (fallback.empty()) return 0.0;
  return double(std::count(fallback.begin(), fallback.end(), true)) / double(fallback.size());
}

Plan plan_with_contingency(const PlanningSession& session, const PlannerOptions& options,
                           const ContingencyOptions& contingency) {
  const PlanningContext& base = session.context();
  Plan best = session.plan(options);
  if (best.status != PlanStatus::kFound) return best;
  std::vector<bool> fallback = fallback_nodes(base, best.smoothed, options.execution_model);
  double best_share = fallback_share(fallback);
  const double budget = (1.0 + contingency.tolerance) * best.smoothed.cost_m3;
  std::size_t candidates = 1;

  const LatticeGeometry& g = session.map().geometry();
  AvailabilityMaps maps = session.availability();
  const NodeIndex start = best.smoothed.nodes.front().index;
  const NodeIndex goal = best.smoothed.nodes.back().index;
  Plan last = best;
  for (int round = 0; round < contingency.rounds && contingency.tolerance > 0.0; ++round) {
    bool blocked_any = false;
    for (std::size_t i = 0; i < fallback.size(); ++i) {
      if (fallback[i]) continue;
      const NodeIndex& c = last.smoothed.nodes[i].index;
      for (int dk = -1; dk <= 1; ++dk) {
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const NodeIndex n{c.i + di, c.j + dj, c.k + dk};
            if (!g.contains(n) || n == start || n == goal) continue;
            if (maps.navigation_mask(g.id(n)) != 0) blocked_any = true;
            maps.block(g.id(n));
          }
        }
      }
    }
    if (!blocked_any) break;
    const PlanningContext context{base.scenario, base.map,        maps,   base.safety,
                                  base.cost,     base.cost_to_go, nullptr};
    Plan candidate = plan_in_context(context, options);
    if (candidate.status != PlanStatus::kFound) break;
    ++candidates;
    fallback = fallback_nodes(base, candidate.smoothed, options.execution_model);
    const double share = fallback_share(fallback);
    if (candidate.smoothed.cost_m3 <= budget && share > best_share) {
      best = candidate;
      best_share = share;
    }
    last = std::move(candidate);
    if (last.smoothed.cost_m3 > budget) break;  // further blocking only costs more
  }
  best.contingency = ContingencySummary{best_share, contingency.tolerance, candidates};
  return best;
}

}  // namespace corridor
