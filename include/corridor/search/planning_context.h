// Everything a planner, the smoother and the path evaluator read about one problem: the
// scenario, its labelled map, the availability maps, the safety test and the cost objective.
//
// The context only refers to these objects; they must outlive it. All are immutable, so one
// context may serve several planners running concurrently.
#pragma once

#include "corridor/availability/availability_maps.h"
#include "corridor/problem/scenario.h"
#include "corridor/map/lattice.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"

namespace corridor {

class CostToGo;
struct StartState;

struct PlanningContext {
  const Scenario& scenario;
  const OccupancyMap& map;
  const AvailabilityMaps& availability;
  const SafetyTest& safety;
  const CostObjective& cost;
  // Precomputed cost-to-go heuristic for the scenario's goal; the planner computes its own when
  // this is null (search/cost_to_go.h).
  const CostToGo* cost_to_go = nullptr;
  // Where every search, evaluation and smoothing starts; null: the scenario's start with P_start
  // (search/start_state.h, a replan in flight).
  const StartState* start = nullptr;

  const LatticeGeometry& geometry() const { return map.geometry(); }
};

}  // namespace corridor
