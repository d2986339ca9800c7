#include "corridor/pipeline/planning_session.h"

#include <chrono>

#include "corridor/smoothing/smoother.h"

namespace corridor {
namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

PlanningSession::PlanningSession(Scenario scenario, const SessionOptions& options)
    : construction_start_ms_(now_ms()),
      scenario_(std::move(scenario)),
      map_(build_occupancy_map(scenario_)),
      availability_(AvailabilityMaps::compute(map_, scenario_.landmarks, scenario_.availability,
                                              options.threads)),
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
  Plan plan;
  plan.scenario = scenario_.name;
  plan.modes = options.modes.name;
  plan.execution_model = std::string(to_string(options.execution_model));

  const SearchResult search = StrategyPlanner(context_).solve(options);
  plan.status = search.status;
  plan.message = search.message;
  plan.stats = search.stats;
  if (search.path.empty()) return plan;

  // The plan's numbers come from re-evaluating the path, not from the search's labels: the
  // evaluator is the witness that every edge passes every check.
  const auto t0 = now_ms();
  PathEvaluation raw = evaluate_path(context_, search.path, options.execution_model);
  if (!raw.valid) {
    plan.status = PlanStatus::kNoPath;
    plan.message = "internal error: the searched path fails re-evaluation: " + raw.problem;
    return plan;
  }
  plan.raw = std::move(raw.path);
  if (plan.status == PlanStatus::kFound) {
    if (options.smooth) {
      SmoothingResult smoothed =
          smooth_path(context_, search.path, search.modes, options.execution_model);
      plan.smoothed = std::move(smoothed.evaluation.path);
    } else {
      plan.smoothed = plan.raw;
    }
  }
  plan.stats.time_ms += now_ms() - t0;
  return plan;
}

}  // namespace corridor
