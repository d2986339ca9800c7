#include "corridor/simulation/event_flight.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "corridor/core/mode_descriptor.h"
#include "corridor/pipeline/replan.h"
#include "corridor/safety/safety.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor {
namespace {

// Whether `mode` may be flown on the leg into `to` under `maps`: at every lattice node the leg
// passes near (the planner's rule for smoothed segments, docs/model.md section 9).
bool navigation_holds(const AvailabilityMaps& maps, const NodeIndex& from, const NodeIndex& to,
                      NavigationMode mode) {
  const LatticeGeometry& g = maps.geometry();
  for (const NodeIndex& n : nodes_near_segment(g, from, to)) {
    if (g.contains(n) && !maps.available(g.id(n), mode)) return false;
  }
  return true;
}

double flight_cost(const PlanningSession& session, const Flight& flight, ExecutionModelKind kind) {
  const Mat3 S = safety_shape(session.scenario().vehicle.safety_distance);
  const auto shape = [&](const NodePrediction& n) {
    const Mat6& E = kind == ExecutionModelKind::kPaper ? n.E_paper : n.E_joint;
    return augmented_shape(E.topLeftCorner<3, 3>(), S);
  };
  double cost = 0.0;
  for (std::size_t l = 0; l + 1 < flight.nodes.size(); ++l) {
    cost +=
        session.context().cost.edge_cost(flight.nodes[l].position, shape(flight.nodes[l]),
                                         flight.nodes[l + 1].position, shape(flight.nodes[l + 1]));
  }
  return cost;
}

Result<FlownMission> fly(const PlanningSession& session, Flight flight, std::string name,
                         ExecutionModelKind kind, const SimulationOptions& options) {
  FlownMission m;
  m.name = std::move(name);
  flight.name = m.name;
  Result<MonteCarloResult> mc = simulate_flight(session.context(), flight, options);
  if (!mc) return mc.error();
  m.runs = mc->runs;
  m.collisions = mc->collisions();
  m.collision_rate = m.runs == 0 ? 0.0 : double(m.collisions) / double(m.runs);
  m.collision_ci = wilson_interval(m.collisions, m.runs);
  m.cost_m3 = flight_cost(session, flight, kind);
  m.flight = std::move(flight);
  return m;
}

// The step of each smoothed node and its guidance reference.
struct FlownStep {
  PathStep step;
  std::optional<GuidanceReference> reference;
};

void append(const PlanPath& path, std::size_t begin, std::size_t end, std::vector<FlownStep>& out) {
  for (std::size_t i = begin; i < end; ++i) {
    FlownStep s;
    s.step.node = path.nodes[i].index;
    s.step.navigation = path.nodes[i].navigation.value_or(NavigationMode::kIns);
    s.step.guidance = path.nodes[i].guidance.value_or(GuidanceMode::kWaypoint);
    s.reference = path.nodes[i].guidance_reference;
    out.push_back(s);
  }
}

}  // namespace

void degrade_flight(const PlanningSession& session, const AvailabilityMaps& maps,
                    std::size_t first_leg, Flight& flight, const StartState* start) {
  const LatticeGeometry& g = maps.geometry();
  for (std::size_t l = first_leg; l < flight.legs.size(); ++l) {
    FlightLeg& leg = flight.legs[l];
    const NodeIndex& from = flight.nodes[l].index;
    const NodeIndex& to = flight.nodes[l + 1].index;
    const NodeId end = g.id(to);
    if (leg.navigation == NavigationMode::kLandmark) {
      leg.landmarks.clear();
      for (const std::uint32_t i : maps.visible_landmarks(end)) {
        leg.landmarks.push_back(session.scenario().landmarks[i]);
      }
      if (leg.landmarks.empty()) leg.navigation = NavigationMode::kIns;
    } else if (leg.navigation != NavigationMode::kIns &&
               !navigation_holds(maps, from, to, leg.navigation)) {
      leg.navigation = NavigationMode::kIns;
    }
    // A guidance mode whose reference the maps no longer offer on the leg (a wall missing)
    // falls back to waypoint tracking, which needs none.
    if (descriptor(leg.guidance).needs_edge_reference &&
        !maps.edge_reference(leg.guidance, end, (leg.to - leg.from).normalized())) {
      leg.guidance = GuidanceMode::kWaypoint;
      leg.reference.reset();
    }
  }
  repredict(session, flight, start);
}

Status apply_to_flight(const PlanningSession& session, std::span<const Observation> observations,
                       Flight& flight, const StartState* start) {
  if (observations.empty()) return Ok{};
  AvailabilityMaps maps = session.availability();
  for (const Observation& o : observations) {
    if (std::string problem = observation_problem(o, session.scenario()); !problem.empty()) {
      return make_error(ErrorCode::kInvalidInput, problem);
    }
    apply_observation(o, session.scenario(), flight.nodes.front().position, maps);
  }
  degrade_flight(session, maps, 0, flight, start);
  return Ok{};
}

Result<EventFlightReport> fly_with_events(const PlanningSession& session, const Plan& plan,
                                          std::span<const Observation> events,
                                          const SimulationOptions& options) {
  const Result<PlannerOptions> planner = planner_options_of(plan);
  if (!planner) return planner.error();
  const ExecutionModelKind kind = planner->execution_model;
  if (plan.status != PlanStatus::kFound || plan.smoothed.nodes.size() < 2) {
    return make_error(ErrorCode::kInvalidInput, "the plan has no path to fly");
  }
  const std::optional<StartState> start = start_state_of(plan);
  const StartState* start_ptr = start ? &*start : nullptr;
  EventFlightReport report;
  report.events.assign(events.begin(), events.end());
  for (const Observation& o : events) {
    if (std::string problem = observation_problem(o, session.scenario()); !problem.empty()) {
      return make_error(ErrorCode::kInvalidInput, problem);
    }
  }

  // Events grouped by the node of the original plan where they take effect.
  const auto node_at = [](const PlanPath& path, double t) {
    std::size_t k = 0;
    while (k < path.nodes.size() && path.nodes[k].t_s < t) ++k;
    return k;
  };
  struct Group {
    double t_s;
    std::vector<Observation> observations;
  };
  std::vector<Group> groups;
  for (const Observation& o : events) {
    const std::size_t k = node_at(plan.smoothed, o.t_s);
    if (k + 1 >= plan.smoothed.nodes.size()) {
      ++report.ignored_events;
      continue;
    }
    const double t = plan.smoothed.nodes[k].t_s;
    if (groups.empty() || groups.back().t_s != t) groups.push_back({t, {}});
    groups.back().observations.push_back(o);
  }

  // (a) blind: the plan, each leg from an event's node on degraded by the maps then.
  Result<Flight> blind = flight_from_plan(session, plan.smoothed, kind, "blind", start_ptr);
  if (!blind) return blind.error();
  if (plan.replan) {
    Result<std::vector<Observation>> seen = ReplanSession::observations_of(plan);
    if (!seen) return seen.error();
    if (Status s = apply_to_flight(session, *seen, *blind, start_ptr); !s) return s.error();
  }
  {
    AvailabilityMaps maps = session.availability();
    for (const Group& group : groups) {
      const std::size_t k = node_at(plan.smoothed, group.t_s);
      for (const Observation& o : group.observations) {
        apply_observation(o, session.scenario(), plan.smoothed.nodes[k].position, maps);
      }
      degrade_flight(session, maps, k, *blind, start_ptr);
    }
  }

  // (b) replanned: at each group's node, replan from there and fly the new plan.
  const ReplanSession replanner(session);
  std::vector<FlownStep> flown;
  std::vector<std::pair<std::size_t, std::vector<Observation>>> applied;  // first leg, events
  Plan current = plan;
  for (const Group& group : groups) {
    const std::size_t k = node_at(current.smoothed, group.t_s);
    if (k + 1 >= current.smoothed.nodes.size()) continue;
    ReplanRequest request;
    request.at_node = k;
    request.observations = group.observations;
    ReplanStep step;
    step.at_node = k;
    step.t_s = current.smoothed.nodes[k].t_s;
    step.observations = group.observations.size();
    Result<ReplanResult> result = replanner.replan(current, request);
    const std::size_t node_in_flight = flown.empty() ? k : flown.size() - 1 + k;
    applied.emplace_back(node_in_flight, group.observations);
    if (!result) {
      step.outcome = result.error().message;
    } else if (result->plan.status != PlanStatus::kFound) {
      step.outcome = std::string(to_string(result->plan.status)) + ": " + result->plan.message;
      step.time_ms = result->total_ms;
    } else {
      step.outcome = result->kept ? "kept" : "replanned";
      step.time_ms = result->total_ms;
      // Through node K with the modes of the leg into it; the new plan's first node is K.
      append(current.smoothed, flown.empty() ? 0 : 1, k + 1, flown);
      current = std::move(result->plan);
    }
    report.replans.push_back(step);
  }
  append(current.smoothed, flown.empty() ? 0 : 1, current.smoothed.nodes.size(), flown);
  std::vector<PathStep> steps;
  steps.reserve(flown.size());
  for (const FlownStep& s : flown) steps.push_back(s.step);
  Result<Flight> replanned = flight_from_steps(session, steps, "replanned");
  if (!replanned) return replanned.error();
  for (std::size_t s = 1; s < flown.size(); ++s) {
    use_plan_reference(flown[s].reference, replanned->legs[s - 1]);
  }
  repredict(session, *replanned, start_ptr);
  if (plan.replan) {
    Result<std::vector<Observation>> seen = ReplanSession::observations_of(plan);
    if (!seen) return seen.error();
    if (Status s = apply_to_flight(session, *seen, *replanned, start_ptr); !s) return s.error();
  }
  {
    AvailabilityMaps maps = session.availability();
    for (const auto& [first_leg, observations] : applied) {
      for (const Observation& o : observations) {
        apply_observation(o, session.scenario(), replanned->nodes[first_leg].position, maps);
      }
      degrade_flight(session, maps, first_leg, *replanned, start_ptr);
    }
  }

  Result<FlownMission> a = fly(session, std::move(*blind), "blind", kind, options);
  if (!a) return a.error();
  Result<FlownMission> b = fly(session, std::move(*replanned), "replanned", kind, options);
  if (!b) return b.error();
  report.blind = std::move(*a);
  report.replanned = std::move(*b);
  return report;
}

std::string event_flight_report_json(const EventFlightReport& report) {
  using Json = nlohmann::json;
  Json j;
  j["format"] = kEventFlightFormat;
  Json events = Json::array();
  for (const Observation& o : report.events) {
    events.push_back({{"t_s", o.t_s}, {"event", observation_text(o)}});
  }
  j["events"] = events;
  j["ignored_events"] = report.ignored_events;
  Json replans = Json::array();
  for (const ReplanStep& r : report.replans) {
    // The replanning time measures the machine: left out so that the same input writes the
    // same bytes.
    replans.push_back({{"at_node", r.at_node},
                       {"t_s", r.t_s},
                       {"observations", r.observations},
                       {"outcome", r.outcome}});
  }
  j["replans"] = replans;
  for (const FlownMission* m : {&report.blind, &report.replanned}) {
    j[m->name] = {{"length_m", m->flight.length_m()},
                  {"duration_s", m->flight.duration_s()},
                  {"ins_only_s", m->flight.ins_only_time_s()},
                  {"cost_m3", m->cost_m3},
                  {"runs", m->runs},
                  {"collisions", m->collisions},
                  {"collision_rate", m->collision_rate},
                  {"collision_ci", {m->collision_ci.low, m->collision_ci.high}}};
  }
  return j.dump(2) + "\n";
}

}  // namespace corridor
