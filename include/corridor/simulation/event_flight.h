// A mission flown with in-flight events (issue 18, docs/replanning.md): the observations of an
// event file happen at their times, and the Monte Carlo flies the same plan twice through the
// changed world:
//  - blind: the vehicle keeps its plan and does not know; from the node where an event takes
//    effect, each leg loses what the event removed (GPS, optical flow or landmark navigation
//    there becomes INS-only, a missing landmark is not seen, wall following without a wall
//    becomes waypoint tracking on the estimate);
//  - replanned: at that node the vehicle replans (pipeline/replan.h) with the belief it has
//    there and flies the new plan.
// An event at time t takes effect at the first smoothed node reached at or after t (the vehicle
// checks its sensors and replans at nodes); both flights change there. The replan is computed
// once: it depends on the filter's P (deterministic: the filter's gains follow the nominal path)
// and the predicted E, not on a run's draws, so every run's vehicle would make the same plan.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "corridor/pipeline/observation.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/plan.h"
#include "corridor/simulation/flight.h"
#include "corridor/simulation/simulator.h"
#include "corridor/simulation/statistics.h"

namespace corridor {

// One replan of the replanned flight.
struct ReplanStep {
  std::size_t at_node = 0;  // in the plan then flown
  double t_s = 0.0;
  std::size_t observations = 0;
  std::string outcome;  // "kept", "replanned", or the no_path / error message (flies on blind)
  double time_ms = 0.0;
};

struct FlownMission {
  std::string name;  // "blind", "replanned"
  Flight flight;
  // The tube volume of the flight's own prediction (plan's execution model), m^3: what the
  // mission cost as flown, with the degraded modes of a blind vehicle.
  double cost_m3 = 0.0;
  std::size_t runs = 0;
  std::size_t collisions = 0;
  double collision_rate = 0.0;
  Interval collision_ci;
};

struct EventFlightReport {
  std::vector<Observation> events;
  std::size_t ignored_events = 0;  // at or after the goal
  std::vector<ReplanStep> replans;
  FlownMission blind;
  FlownMission replanned;
};

// Removes from the legs of `flight` from `first_leg` on what `maps` no longer have (the blind
// vehicle's degradation above; for a plan that respects `maps` only the landmark lists change)
// and re-predicts from `start`.
void degrade_flight(const PlanningSession& session, const AvailabilityMaps& maps,
                    std::size_t first_leg, Flight& flight, const StartState* start);

// A replanned plan's flight in the world its observations describe (its landmark lists).
Status apply_to_flight(const PlanningSession& session, std::span<const Observation> observations,
                       Flight& flight, const StartState* start);

// Flies `plan` with `events` both ways (runs, seed, threads from `options`). Errors: those of
// flight_from_plan and simulate_flight; an event the scenario cannot have.
Result<EventFlightReport> fly_with_events(const PlanningSession& session, const Plan& plan,
                                          std::span<const Observation> events,
                                          const SimulationOptions& options);

// The report as JSON (corridor-events-sim/1, docs/replanning.md), the same bytes for the same
// input.
inline constexpr const char* kEventFlightFormat = "corridor-events-sim/1";
std::string event_flight_report_json(const EventFlightReport& report);

}  // namespace corridor
