#include "corridor/pipeline/contingency.h"

#include <algorithm>
#include <cmath>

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

std::optional<FallbackDescent> fallback_descent(const PlanningContext& context,
                                                ExecutionModelKind execution_model) {
  if (context.start == nullptr) return std::nullopt;
  std::vector<PathStep> down = descent(context, context.start->node);
  if (down.empty()) return std::nullopt;
  PathEvaluation flown = evaluate_path(context, down, execution_model);
  // Clear edges before the first that is not (all of them when valid).
  const std::size_t clear = flown.valid ? down.size() - 1 : flown.failed_edge;
  FallbackDescent out;
  out.reaches_approach = flown.valid;
  out.clear_s = double(clear) * context.geometry().resolution.z() / context.scenario.vehicle.speed;
  if (!out.reaches_approach && (clear == 0 || out.clear_s < kFallbackDescentS)) {
    return std::nullopt;
  }
  if (!flown.valid) {
    // The clear part only: re-evaluated, it passes every check.
    down.resize(clear + 1);
    flown = evaluate_path(context, down, execution_model);
    if (!flown.valid) return std::nullopt;
  }
  out.path = std::move(flown.path);
  return out;
}

std::vector<bool> fallback_nodes(const PlanningContext& context, const PlanPath& path,
                                 ExecutionModelKind execution_model) {
  std::vector<bool> out(path.nodes.size(), false);
  const std::vector<PathStep> steps = steps_of(path);
  const std::vector<StartState> beliefs = beliefs_along(context, steps, execution_model);
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    PlanningContext at = context;
    at.start = &beliefs[i];
    out[i] = fallback_descent(at, execution_model).has_value();
  }
  return out;
}

double fallback_share(const std::vector<bool>& fallback) {
  if (fallback.empty()) return 0.0;
  return double(std::count(fallback.begin(), fallback.end(), true)) / double(fallback.size());
}

namespace {

// Whether `a` is `b` or one of its 26 neighbours.
bool adjacent(const NodeIndex& a, const NodeIndex& b) {
  return std::abs(a.i - b.i) <= 1 && std::abs(a.j - b.j) <= 1 && std::abs(a.k - b.k) <= 1;
}

// Blocks (no mode) the smoothed nodes of `path` without a fallback and the lattice nodes along the
// segments joining two of them, within `radius` lattice steps, except next to `start` and `goal`
// (the search must still leave the one and reach the other). Returns whether a node that had a
// mode was blocked.
bool block_unsafe(const LatticeGeometry& g, const PlanPath& path, const std::vector<bool>& fallback,
                  int radius, const NodeIndex& start, const NodeIndex& goal,
                  AvailabilityMaps& maps) {
  bool blocked_any = false;
  const auto block_around = [&](const NodeIndex& c) {
    for (int dk = -radius; dk <= radius; ++dk) {
      for (int dj = -radius; dj <= radius; ++dj) {
        for (int di = -radius; di <= radius; ++di) {
          const NodeIndex n{c.i + di, c.j + dj, c.k + dk};
          if (!g.contains(n) || adjacent(n, start) || adjacent(n, goal)) continue;
          if (maps.navigation_mask(g.id(n)) != 0) blocked_any = true;
          maps.block(g.id(n));
        }
      }
    }
  };
  const double step_m = g.resolution.minCoeff() / 2.0;  // no lattice node along a leg is skipped
  for (std::size_t i = 0; i < path.nodes.size(); ++i) {
    if (fallback[i]) continue;
    // The start and the goal themselves cannot be avoided; the legs from and to them can.
    if (i > 0 && i + 1 < path.nodes.size()) block_around(path.nodes[i].index);
    if (i + 1 == path.nodes.size() || fallback[i + 1]) continue;
    const Vec3 a = path.nodes[i].position;
    const Vec3 b = path.nodes[i + 1].position;
    const int samples = int(std::ceil((b - a).norm() / step_m));
    for (int s = 1; s < samples; ++s) {
      if (const auto n = g.nearest(a + (b - a) * (double(s) / double(samples)))) block_around(*n);
    }
  }
  return blocked_any;
}

}  // namespace

Plan plan_with_contingency(const PlanningSession& session, const PlannerOptions& options,
                           const ContingencyOptions& contingency) {
  return choose_contingency_plan(session, options, session.plan(options), contingency);
}

Plan choose_contingency_plan(const PlanningSession& session, const PlannerOptions& options,
                             Plan first, const ContingencyOptions& contingency) {
  const PlanningContext& base = session.context();
  Plan best = std::move(first);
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
  // The blocks accumulate from round to round; when the last candidate has nothing left to block
  // (its unsafe nodes are blocked already, or next to the start or the goal) they widen.
  constexpr int kMaxBlockRadius = 2;
  int radius = 0;
  int searches = 0;
  while (searches < contingency.rounds && contingency.tolerance > 0.0) {
    if (!block_unsafe(g, last.smoothed, fallback, radius, start, goal, maps)) {
      if (++radius > kMaxBlockRadius) break;
      continue;
    }
    ++searches;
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
