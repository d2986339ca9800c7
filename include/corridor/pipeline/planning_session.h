// The whole planning pipeline, from a scenario to a plan: build the labelled map and the
// availability maps, search (section V.E), re-evaluate the path from scratch, smooth it
// (section V.F) and assemble the plan of docs/formats.md.
//
// A `PlanningSession` owns everything derived from one scenario, so that several runs (mode sets,
// execution models) share the map, availability maps and distance field. It is immutable after
// construction; `plan` may be called from several threads at once.
#pragma once

#include <functional>
#include <memory>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/stop.h"
#include "corridor/problem/scenario.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/search/plan.h"
#include "corridor/search/planner.h"
#include "corridor/search/planning_context.h"

namespace corridor {

struct SessionOptions {
  int threads = 1;  // for the availability maps, >= 1
  // Polled by every stage of the set-up (labelled map, availability maps, distance field,
  // cost-to-go); when it says stop, the remaining stages are skipped and setup_status() says
  // which limit ended which stage. Must outlive the constructor only.
  const StopCondition* stop = nullptr;

  // The extension points of safety/safety.h and safety/cost.h, injected: each factory is called
  // once, after the labelled map is built, and the session owns what it returns. Empty (the
  // default): today's DistanceFieldSafetyTest on the map and TubeVolumeCost with the vehicle's
  // safety distance. A custom SafetyTest must keep the contract of safety.h (never accept what
  // the exact test rejects, or document that it is not a safety guarantee); a custom
  // CostObjective's heuristic must stay admissible and consistent (cost.h). A factory must not
  // return null (std::invalid_argument: a bug of the caller, not an input problem).
  std::function<std::unique_ptr<SafetyTest>(const OccupancyMap& map)> safety_test;
  std::function<std::unique_ptr<CostObjective>(const Scenario& scenario)> cost_objective;

  // Refuses values the session cannot run with (threads < 1), naming the option.
  Status validate() const;
};

// The pipeline's steps (search, re-evaluation, smoothing, georeference) over any context: the
// session's own, or one a replan derives from it (pipeline/replan.h: edited availability maps, a
// start in flight).
Plan plan_in_context(const PlanningContext& context, const PlannerOptions& options);
// The steps after the search: the plan of `search`, a result of StrategyPlanner::solve over
// `context` with `options` (plan_in_context is this on a fresh search).
Plan plan_from_search(const PlanningContext& context, const PlannerOptions& options,
                      const SearchResult& search);
// A georeferenced scenario's plan records its frame and every node's WGS84 position.
void georeference_plan(const Scenario& scenario, Plan& plan);

class PlanningSession {
 public:
  // The scenario is taken as given: read ones are valid (load_scenario validates), one built in
  // code should pass validate() first, or use `create`.
  explicit PlanningSession(Scenario scenario, const SessionOptions& options = {});
  // validate(scenario), options.validate(), the session, then check_endpoints: the one call for a
  // scenario built in code, with the reader's messages for what it would refuse.
  static Result<std::unique_ptr<PlanningSession>> create(Scenario scenario,
                                                         const SessionOptions& options = {});
  PlanningSession(const PlanningSession&) = delete;
  PlanningSession& operator=(const PlanningSession&) = delete;

  // Search, re-evaluation, smoothing; never throws for a problem of the input. After a stopped
  // set-up: a budget_exceeded plan without a path that says why (no search runs on incomplete
  // maps).
  Plan plan(const PlannerOptions& options) const;

  // Ok, or kBudgetExceeded naming the limit and the stage when SessionOptions::stop ended the
  // set-up: the maps are then incomplete (conservative, but not the scenario's).
  const Status& setup_status() const { return setup_status_; }

  const Scenario& scenario() const { return scenario_; }
  const OccupancyMap& map() const { return map_; }
  const AvailabilityMaps& availability() const { return availability_; }
  const PlanningContext& context() const { return context_; }
  // Map, availability maps, distance field and cost-to-go table.
  double setup_ms() const { return setup_ms_; }

 private:
  double construction_start_ms_;  // first member: setup time covers every other member
  Scenario scenario_;
  OccupancyMap map_;
  AvailabilityMaps availability_;
  std::unique_ptr<SafetyTest> safety_;
  std::unique_ptr<CostObjective> cost_;
  std::optional<CostToGo> cost_to_go_;  // for the scenario's goal, shared by every run
  PlanningContext context_;
  double setup_ms_ = 0.0;
  Status setup_status_ = Ok{};
  PlanReason setup_reason_ = PlanReason::kNotRun;  // the budget reason when setup_status_ failed
};

}  // namespace corridor
