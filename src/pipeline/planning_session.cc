#include "corridor/pipeline/planning_session.h"

#include <stdexcept>
#include <string>

#include "clock.h"
#include "corridor/problem/city_map.h"
#include "corridor/search/risk.h"
#include "corridor/smoothing/smoother.h"

namespace corridor {
namespace {

// Operating limits are airspace, not matter: the availability maps (GPS sky view, optical flow,
// landmarks, walls) see the map without them.
// An extension mode the vehicle does not have is not computed (its rule may cost set-up time).
AvailabilityMaps compute_availability(const Scenario& s, const OccupancyMap& map,
                                      const SessionOptions& options) {
  AvailabilityParams params = s.availability;
  params.computed_modes =
      std::uint8_t(params.computed_modes & (kPaperNavigationModes | s.modes.navigation));
  if (s.limits.empty()) {
    return AvailabilityMaps::compute(map, s.landmarks, params, options.threads, options.stop);
  }
  const OccupancyMap physical = build_occupancy_map(s, /*with_limits=*/false, options.stop);
  return AvailabilityMaps::compute(physical, s.landmarks, params, options.threads, options.stop);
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

std::unique_ptr<SafetyTest> make_safety_test(const SessionOptions& options,
                                             const OccupancyMap& map) {
  if (!options.safety_test) return std::make_unique<DistanceFieldSafetyTest>(map, options.stop);
  std::unique_ptr<SafetyTest> test = options.safety_test(map);
  // A programming error of the caller, not an input problem: the context needs an object.
  if (!test) throw std::invalid_argument("SessionOptions::safety_test returned null");
  return test;
}

std::unique_ptr<CostObjective> make_cost(const SessionOptions& options, const Scenario& s) {
  if (!options.cost_objective) return std::make_unique<TubeVolumeCost>(s.vehicle.safety_distance);
  std::unique_ptr<CostObjective> cost = options.cost_objective(s);
  if (!cost) throw std::invalid_argument("SessionOptions::cost_objective returned null");
  return cost;
}

}  // namespace

Status SessionOptions::validate() const {
  if (threads < 1) {
    return make_error(
        ErrorCode::kInvalidInput,
        "SessionOptions::threads: expected an integer >= 1, got " + std::to_string(threads));
  }
  return Ok{};
}

Result<std::unique_ptr<PlanningSession>> PlanningSession::create(Scenario scenario,
                                                                 const SessionOptions& options) {
  if (Status valid = corridor::validate(scenario); !valid) return valid.error();
  if (Status valid = options.validate(); !valid) return valid.error();
  auto session = std::make_unique<PlanningSession>(std::move(scenario), options);
  if (Status endpoints = check_endpoints(session->scenario(), session->map()); !endpoints) {
    return endpoints.error();
  }
  return session;
}

PlanningSession::PlanningSession(Scenario scenario, const SessionOptions& options)
    : construction_start_ms_(now_ms()),
      scenario_(std::move(scenario)),
      map_(build_occupancy_map(scenario_, /*with_limits=*/true, options.stop)),
      availability_(compute_availability(scenario_, map_, options)),
      safety_(make_safety_test(options, map_)),
      cost_(make_cost(options, scenario_)),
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
    setup_reason_ = budget_reason(options.stop->cause());
  }
  setup_ms_ = now_ms() - construction_start_ms_;
}

Plan PlanningSession::plan(const PlannerOptions& options) const {
  if (!setup_status_) {
    Plan plan;
    plan.scenario = scenario_.name;
    plan.modes = options.modes.name;
    plan.execution_model = options.execution_model;
    if (scenario_.georeference) plan.georeference = scenario_.georeference;
    plan.status = PlanStatus::kBudgetExceeded;
    plan.reason = setup_reason_;
    plan.message = setup_status_.error().message + " (set-up; no search was run)";
    return plan;
  }
  return plan_in_context(context_, options);
}

Plan plan_in_context(const PlanningContext& context, const PlannerOptions& options) {
  return plan_from_search(context, options, StrategyPlanner(context).solve(options));
}

Plan plan_from_search(const PlanningContext& context, const PlannerOptions& options,
                      const SearchResult& search) {
  const Scenario& scenario = context.scenario;
  Plan plan;
  plan.scenario = scenario.name;
  plan.modes = options.modes.name;
  plan.execution_model = options.execution_model;
  if (scenario.georeference) plan.georeference = scenario.georeference;

  plan.status = search.status;
  plan.reason = search.reason;
  plan.message = search.message;
  plan.stats = search.stats;
  if (search.path.empty()) return plan;

  // The plan's numbers come from re-evaluating the path, not from the search's labels: the
  // evaluator is the witness that every edge passes every check.
  const auto t0 = now_ms();
  PathEvaluation raw = evaluate_path(context, search.path, options.execution_model);
  if (!raw.valid) {
    plan.status = PlanStatus::kNoPath;
    plan.reason = PlanReason::kReevaluationFailed;
    plan.message = "internal error: the searched path fails re-evaluation: " + raw.problem;
    return plan;
  }
  plan.raw = std::move(raw.path);
  if (plan.status == PlanStatus::kFound) {
    if (options.smooth) {
      SmoothingOptions smoothing;
      smoothing.risk_limit = options.risk;
      SmoothingResult smoothed =
          smooth_path(context, search.path, search.modes, options.execution_model, smoothing);
      plan.smoothed = std::move(smoothed.evaluation.path);
      keep_raw_unless_smoothing_pays(context, options, search.path, smoothed.steps, plan);
    } else {
      plan.smoothed = plan.raw;
    }
    if (options.risk) {
      const PathRisk flown =
          path_risk_bound(context, steps_of(plan.smoothed), options.execution_model);
      plan.stats.risk_bound = flown.ok() ? flown.bound : 1.0;
    }
  }
  georeference_plan(scenario, plan);
  plan.stats.time_ms += now_ms() - t0;
  return plan;
}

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

}  // namespace corridor
