#include "corridor/pipeline/planning_session.h"

#include <chrono>

#include "corridor/io/city_map.h"
#include "corridor/search/risk.h"
#include "corridor/smoothing/smoother.h"

namespace corridor {
namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Operating limits are airspace, not matter: the availability maps (GPS sky view, optical flow,
// landmarks, walls) see the map without them.
// An extension mode the vehicle does not have is not computed (its rule may cost set-up time).
AvailabilityMaps compute_availability(const Scenario& s, const OccupancyMap& map, int threads) {
  AvailabilityParams params = s.availability;
  params.computed_modes =
      std::uint8_t(params.computed_modes & (kPaperNavigationModes | s.modes.navigation));
  if (s.limits.empty()) return AvailabilityMaps::compute(map, s.landmarks, params, threads);
  const OccupancyMap physical = build_occupancy_map(s, /*with_limits=*/false);
  return AvailabilityMaps::compute(physical, s.landmarks, params, threads);
}

// A georeferenced scenario's plan records its frame and every node's WGS84 position.
void georeference_plan(const Scenario& s, Plan& plan) {
  if (!s.georeference) return;
  plan.georeference = s.georeference;
  if (!s.city || !s.city->frame) return;
  for (PlanPath* path : {&plan.raw, &plan.smoothed}) {
    for (PlanNode& node : path->nodes) {
      if (const Result<Vec2> ll = s.city->frame->local_to_lat_lon(node.position))
        node.lat_lon = *ll;
    }
  }
}

// The multi-label and risk-bounded searches promise what their raw path achieves (docs/model.md
// section 8a): the smoothed path replaces it only when it costs no more and, under a risk limit,
// its own collision bound stays within the limit. The single-label search keeps the smoother's
// 1 % allowance (its plans keep their bytes).
void keep_raw_unless_smoothing_pays(const PlanningContext& context, const PlannerOptions& options,
                                    std::span<const PathStep> raw_steps,
                                    std::span<const PathStep> smoothed_steps, Plan& plan) {
  if (options.search != SearchKind::kPareto && !options.risk) return;
  bool keep_raw = plan.smoothed.empty() || plan.smoothed.cost_m3 > plan.raw.cost_m3;
  if (!keep_raw && options.risk) {
    const PathRisk smoothed = path_risk_bound(context, smoothed_steps, options.execution_model);
    const PathRisk raw = path_risk_bound(context, raw_steps, options.execution_model);
    keep_raw = !smoothed.ok() || (smoothed.bound > *options.risk && smoothed.bound > raw.bound);
  }
  if (keep_raw) plan.smoothed = plan.raw;
}

}  // namespace

PlanningSession::PlanningSession(Scenario scenario, const SessionOptions& options)
    : construction_start_ms_(now_ms()),
      scenario_(std::move(scenario)),
      map_(build_occupancy_map(scenario_)),
      availability_(compute_availability(scenario_, map_, options.threads)),
      safety_(std::make_unique<DistanceFieldSafetyTest>(map_)),
      cost_(std::make_unique<TubeVolumeCost>(scenario_.vehicle.safety_distance)),
      context_{scenario_, map_, availability_, *safety_, *cost_} {
  if (const auto goal = map_.geometry().nearest(scenario_.goal)) {
    cost_to_go_ = CostToGo::compute(context_, map_.geometry().id(*goal));
    context_.cost_to_go = &*cost_to_go_;
  }
  setup_ms_ = now_ms() - construction_start_ms_;
}

Plan PlanningSession::plan(const PlannerOptions& options) const {
  return plan_in_context(context_, options);
}

Plan plan_in_context(const PlanningContext& context, const PlannerOptions& options) {
  const Scenario& scenario = context.scenario;
  Plan plan;
  plan.scenario = scenario.name;
  plan.modes = options.modes.name;
  plan.execution_model = std::string(to_string(options.execution_model));
  if (scenario.georeference) plan.georeference = scenario.georeference;

  const SearchResult search = StrategyPlanner(context).solve(options);
  plan.status = search.status;
  plan.message = search.message;
  plan.stats = search.stats;
  if (search.path.empty()) return plan;

  // The plan's numbers come from re-evaluating the path, not from the search's labels: the
  // evaluator is the witness that every edge passes every check.
  const auto t0 = now_ms();
  PathEvaluation raw = evaluate_path(context, search.path, options.execution_model);
  if (!raw.valid) {
    plan.status = PlanStatus::kNoPath;
    plan.message = "internal error: the searched path fails re-evaluation: " + raw.problem;
    return plan;
  }
  plan.raw = std::move(raw.path);
  if (plan.status == PlanStatus::kFound) {
    if (options.smooth) {
      SmoothingResult smoothed =
          smooth_path(context, search.path, search.modes, options.execution_model);
      plan.smoothed = std::move(smoothed.evaluation.path);
      keep_raw_unless_smoothing_pays(context_, options, search.path, smoothed.steps, plan);
    } else {
      plan.smoothed = plan.raw;
    }
    if (options.risk) {
      const PathRisk flown =
          path_risk_bound(context_, steps_of(plan.smoothed), options.execution_model);
      plan.stats.risk_bound = flown.ok() ? flown.bound : 1.0;
    }
  }
  georeference_plan(scenario, plan);
  plan.stats.time_ms += now_ms() - t0;
  return plan;
}

}  // namespace corridor
