// The whole planning pipeline, from a scenario to a plan: build the labelled map and the
// availability maps, search (section V.E), re-evaluate the path from scratch, smooth it
// (section V.F) and assemble the plan of FORMATS.md.
//
// A `PlanningSession` owns everything derived from one scenario, so that several runs (mode sets,
// execution models) share the map, availability maps and distance field. It is immutable after
// construction; `plan` may be called from several threads at once.
#pragma once

#include <memory>

#include "corridor/availability/availability_maps.h"
#include "corridor/io/scenario.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/search/plan.h"
#include "corridor/search/planner.h"
#include "corridor/search/planning_context.h"

namespace corridor {

struct SessionOptions {
  int threads = 1;  // for the availability maps
  // Polled by every stage of the set-up (labelled map, availability maps, distance field,
  // cost-to-go); when it says stop, the remaining stages are skipped and setup_status() says
  // which limit ended which stage. Must outlive the constructor only.
  const StopCondition* stop = nullptr;
};

class PlanningSession {
 public:
  explicit PlanningSession(Scenario scenario, const SessionOptions& options = {});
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
};

}  // namespace corridor
