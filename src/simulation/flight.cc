#include "corridor/simulation/flight.h"

#include <array>
#include <cmath>
#include <utility>

#include "corridor/core/mode_descriptor.h"
#include "corridor/guidance/execution_model.h"

namespace corridor {
namespace {

std::string index_text(const NodeIndex& n) {
  return "(" + std::to_string(n.i) + ", " + std::to_string(n.j) + ", " + std::to_string(n.k) + ")";
}

std::vector<Vec3> visible_landmarks(const PlanningSession& session, const NodeIndex& node) {
  std::vector<Vec3> out;
  const NodeId id = session.map().geometry().id(node);
  for (const std::uint32_t l : session.availability().visible_landmarks(id)) {
    out.push_back(session.scenario().landmarks[l]);
  }
  return out;
}

// Fills the nodes and the corridor of `flight` from its legs with both execution models, from
// `start` (a replan's belief; both models start from its P and E) or P_start.
void predict(const PlanningSession& session, std::span<const NodeIndex> steps, Flight& flight,
             const StartState* start) {
  const Scenario& scenario = session.scenario();
  const EdgePropagator<6> paper(scenario.navigation, scenario.guidance, ExecutionModelKind::kPaper);
  const EdgePropagator<6> joint(scenario.navigation, scenario.guidance, ExecutionModelKind::kJoint);
  const Vec3& position_std = scenario.vehicle.initial_position_std;
  const Vec3& velocity_std = scenario.vehicle.initial_velocity_std;
  Belief<6> paper_belief = paper.initial_belief(position_std, velocity_std);
  Belief<6> joint_belief = joint.initial_belief(position_std, velocity_std);
  if (start != nullptr) {
    paper_belief.P = start->P.topLeftCorner<6, 6>();
    paper_belief.E = start->E;
    joint_belief.P = paper_belief.P;
    joint_belief.E = start->E;
    joint_belief.C =
        start->C.rows() == 6 && start->C.cols() == 6 ? Mat6(start->C) : Mat6(-joint_belief.P);
  }
  flight.initial_covariance = joint_belief.P;
  flight.speed = scenario.vehicle.speed;

  const auto node_prediction = [&](const NodeIndex& index, double t, const FlightLeg* into) {
    NodePrediction node;
    node.index = index;
    node.position = session.map().geometry().position(index);
    node.t_s = t;
    if (into != nullptr) {
      node.navigation = into->navigation;
      node.guidance = into->guidance;
    }
    node.P = joint_belief.P;
    node.E_paper = paper_belief.E;
    node.E_joint = joint_belief.E;
    node.C_joint = joint_belief.C;
    return node;
  };

  flight.nodes.clear();
  flight.corridor.clear();
  flight.nodes.push_back(node_prediction(steps.front(), 0.0, nullptr));
  const Vec3 first_direction =
      flight.legs.empty() ? Vec3::UnitX() : (flight.legs[0].to - flight.legs[0].from).normalized();
  flight.corridor.push_back({flight.nodes[0].position, first_direction,
                             paper_belief.E.topLeftCorner<3, 3>(),
                             joint_belief.E.topLeftCorner<3, 3>()});

  std::vector<ScalarMeasurement> scratch;
  std::vector<Belief<6>> paper_trace;
  std::vector<Belief<6>> joint_trace;
  double t = 0.0;
  for (std::size_t l = 0; l < flight.legs.size(); ++l) {
    const FlightLeg& leg = flight.legs[l];
    EdgeSpec edge;
    edge.from = leg.from;
    edge.to = leg.to;
    edge.speed = flight.speed;
    edge.navigation = leg.navigation;
    edge.guidance = leg.guidance;
    edge.reference = leg.reference;
    edge.landmarks = leg.landmarks;
    paper_trace.clear();
    joint_trace.clear();
    paper.propagate(edge, session.map(), paper_belief, scratch, &paper_trace);
    joint.propagate(edge, session.map(), joint_belief, scratch, &joint_trace);
    const Vec3 delta = leg.to - leg.from;
    const Vec3 direction = delta.normalized();
    const std::size_t n = joint_trace.size();
    for (std::size_t i = 0; i < n; ++i) {
      flight.corridor.push_back({leg.from + (double(i + 1) / double(n)) * delta, direction,
                                 paper_trace[i].E.topLeftCorner<3, 3>(),
                                 joint_trace[i].E.topLeftCorner<3, 3>()});
    }
    t += delta.norm() / flight.speed;
    flight.nodes.push_back(node_prediction(steps[l + 1], t, &leg));
  }
}

std::vector<NodeIndex> indices_of(std::span<const PathStep> steps) {
  std::vector<NodeIndex> out;
  out.reserve(steps.size());
  for (const PathStep& step : steps) out.push_back(step.node);
  return out;
}

Status check_supported(const Scenario& scenario) {
  if (scenario.navigation.bias_state) {
    return make_error(ErrorCode::kInvalidInput,
                      scenario.source +
                          ": filter.bias_state: the simulation flies the 6-state "
                          "filter only (no acceleration bias); set it to false");
  }
  return Ok{};
}

}  // namespace

double Flight::length_m() const {
  double length = 0.0;
  for (const FlightLeg& leg : legs) length += (leg.to - leg.from).norm();
  return length;
}

double Flight::ins_only_time_s() const {
  double t = 0.0;
  for (const FlightLeg& leg : legs) {
    if (leg.navigation == NavigationMode::kIns) t += (leg.to - leg.from).norm() / speed;
  }
  return t;
}

void use_plan_reference(const std::optional<GuidanceReference>& reference, FlightLeg& leg) {
  if (reference && reference->mode() == leg.guidance &&
      descriptor(leg.guidance).needs_edge_reference) {
    leg.reference = reference;
  }
}

Result<Flight> flight_from_steps(const PlanningSession& session, std::span<const PathStep> steps,
                                 std::string name) {
  if (Status supported = check_supported(session.scenario()); !supported) return supported.error();
  if (steps.empty()) return make_error(ErrorCode::kInvalidInput, "the flight has no node");
  const LatticeGeometry& g = session.map().geometry();
  Flight flight;
  flight.name = std::move(name);
  std::array<bool, kNavigationModeCount> reads_landmarks{};
  for (int m = 0; m < kNavigationModeCount; ++m) {
    reads_landmarks[std::size_t(m)] = descriptor(NavigationMode(m)).reads_landmarks;
  }
  for (std::size_t s = 0; s < steps.size(); ++s) {
    if (!g.contains(steps[s].node)) {
      return make_error(ErrorCode::kInvalidInput,
                        "node " + index_text(steps[s].node) + " lies outside the map");
    }
  }
  for (std::size_t s = 1; s < steps.size(); ++s) {
    FlightLeg leg;
    leg.from = g.position(steps[s - 1].node);
    leg.to = g.position(steps[s].node);
    leg.navigation = steps[s].navigation;
    leg.guidance = steps[s].guidance;
    if ((leg.to - leg.from).norm() == 0.0) {
      return make_error(ErrorCode::kInvalidInput,
                        "the leg into node " + index_text(steps[s].node) + " has zero length");
    }
    const GuidanceModeDescriptor& guidance = descriptor(leg.guidance);
    if (guidance.needs_edge_reference) {
      leg.reference = session.availability().edge_reference(leg.guidance, g.id(steps[s].node),
                                                            (leg.to - leg.from).normalized());
      if (!leg.reference) {
        return make_error(ErrorCode::kInvalidInput, std::string(guidance.unavailable_text) +
                                                        " on the leg into node " +
                                                        index_text(steps[s].node));
      }
    }
    if (reads_landmarks[std::size_t(leg.navigation)]) {
      leg.landmarks = visible_landmarks(session, steps[s].node);
    }
    flight.legs.push_back(std::move(leg));
  }
  predict(session, indices_of(steps), flight, nullptr);
  return flight;
}

Result<Flight> flight_from_plan(const PlanningSession& session, const PlanPath& path,
                                ExecutionModelKind plan_model, std::string name,
                                const StartState* start) {
  if (Status supported = check_supported(session.scenario()); !supported) return supported.error();
  if (path.nodes.empty()) return make_error(ErrorCode::kInvalidInput, "the plan path is empty");
  const std::vector<PathStep> steps = steps_of(path);
  PlanningContext context = session.context();
  context.start = start;
  const PathEvaluation evaluation = evaluate_path(context, steps, plan_model);
  if (!evaluation.valid) {
    return make_error(ErrorCode::kInvalidInput,
                      "the plan does not fly in this scenario (re-evaluated with the " +
                          std::string(to_string(plan_model)) + " model): " + evaluation.problem);
  }
  Result<Flight> flight = flight_from_steps(session, steps, std::move(name));
  if (!flight) return flight;
  // The plan's references win over the availability maps' (they should be the same wall).
  for (std::size_t s = 1; s < path.nodes.size(); ++s) {
    use_plan_reference(path.nodes[s].guidance_reference, flight->legs[s - 1]);
  }
  predict(session, indices_of(steps), *flight, start);
  return flight;
}

void repredict(const PlanningSession& session, Flight& flight, const StartState* start) {
  std::vector<NodeIndex> indices;
  for (const NodePrediction& node : flight.nodes) indices.push_back(node.index);
  predict(session, indices, flight, start);
}

}  // namespace corridor
