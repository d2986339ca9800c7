#include "corridor/pipeline/planning_session.h"

#include <chrono>

#include "corridor/io/city_map.h"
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
AvailabilityMaps compute_availability(const Scenario& s, const OccupancyMap& map,
                                      const SessionOptions& options) {
  if (s.limits.empty()) {
    return AvailabilityMaps::compute(map, s.landmarks, s.availability, options.threads,
                                     options.stop);
  }
  const OccupancyMap physical = build_occupancy_map(s, /*with_limits=*/false, options.stop);
  return AvailabilityMaps::compute(physical, s.landmarks, s.availability, options.threads,
                                   options.stop);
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

}  // namespace

PlanningSession::PlanningSession(Scenario scenario, const SessionOptions& options)
    : construction_start_ms_(now_ms()),
      scenario_(std::move(scenario)),
      map_(build_occupancy_map(scenario_, /*with_limits=*/true, options.stop)),
      availability_(compute_availability(scenario_, map_, options)),
      safety_(std::make_unique<DistanceFieldSafetyTest>(map_, options.stop)),
      cost_(std::make_unique<TubeVolumeCost>(scenario_.vehicle.safety_distance)),
      context_{scenario_, map_, availability_, *safety_, *cost_} {
  const auto goal = map_.geometry().nearest(scenario_.goal);
  if (goal && !stop_requested(options.stop, "set-up")) {
    cost_to_go_ = CostToGo::compute(context_, map_.geometry().id(*goal), options.stop);
    context_.cost_to_go = &*cost_to_go_;
  }
  // Stages stop early but never run on: every stage after the one stopped saw the latched cause
  // at its first poll.
  if (options.stop != nullptr && options.stop->stopped()) {
    setup_status_ = make_error(ErrorCode::kBudgetExceeded, options.stop->message());
  }
  setup_ms_ = now_ms() - construction_start_ms_;
}

Plan PlanningSession::plan(const PlannerOptions& options) const {
  Plan plan;
  plan.scenario = scenario_.name;
  plan.modes = options.modes.name;
  plan.execution_model = std::string(to_string(options.execution_model));
  if (scenario_.georeference) plan.georeference = scenario_.georeference;
  if (!setup_status_) {
    plan.status = PlanStatus::kBudgetExceeded;
    plan.message = setup_status_.error().message + " (set-up; no search was run)";
    return plan;
  }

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
  georeference_plan(scenario_, plan);
  plan.stats.time_ms += now_ms() - t0;
  return plan;
}

}  // namespace corridor
