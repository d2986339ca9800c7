// What the Monte Carlo flies: a polyline of straight legs, each with its pair of modes, and what
// the two execution models predict for it (docs/model.md sections 3 to 5).
//
// A `Flight` is built from a plan path (the plan's guidance references, such as its walls, and the
// landmarks the availability maps see from each leg's end node) or from a list of path steps
// (references from the availability maps), and
// carries the predictions of both execution models for the same legs: P, E under `paper` and E
// and C = Cov(e, x~) under `joint`, at every node and at every sub-step (the corridor of the
// figure). The predictions come from the planner's own EdgePropagator, so they are exactly what
// a plan made with either model would claim.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/plan.h"
#include "corridor/search/start_state.h"

namespace corridor {

// One straight leg flown at the vehicle's speed with one pair of modes.
struct FlightLeg {
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  // The guidance mode's reference on the leg (GuidanceModeDescriptor::needs_edge_reference; the
  // followed wall under wall following): the plan node `to`'s, else the availability maps'.
  std::optional<GuidanceReference> reference;
  std::vector<Vec3> landmarks;  // under landmark navigation: visible from `to`
};

// The predictions of both models at one node (the end of a leg, or the start).
struct NodePrediction {
  NodeIndex index;
  Vec3 position = Vec3::Zero();
  double t_s = 0.0;
  std::optional<NavigationMode> navigation;  // modes of the leg into the node; none at the start
  std::optional<GuidanceMode> guidance;
  Mat6 P = Mat6::Zero();        // localization covariance (the same under both models)
  Mat6 E_paper = Mat6::Zero();  // flown-path error covariance, paper model
  Mat6 E_joint = Mat6::Zero();  // flown-path error covariance, joint model
  Mat6 C_joint = Mat6::Zero();  // Cov(e, x~) of the joint model
};

// The predicted position covariance at one sub-step, for the figure's corridor.
struct CorridorSample {
  Vec3 position = Vec3::Zero();    // nominal position
  Vec3 direction = Vec3::UnitX();  // unit direction of the leg
  Mat3 E_paper = Mat3::Zero();
  Mat3 E_joint = Mat3::Zero();
};

struct Flight {
  std::string name;  // "plan", "baseline", ...
  double speed = 3.5;
  Mat6 initial_covariance = Mat6::Zero();  // P_start = E_start
  std::vector<FlightLeg> legs;
  std::vector<NodePrediction> nodes;     // legs.size() + 1: the start, then each leg's end
  std::vector<CorridorSample> corridor;  // the start and every sub-step of every leg

  double length_m() const;
  double duration_s() const { return nodes.empty() ? 0.0 : nodes.back().t_s; }
  // Nominal flight time in INS-only navigation, s.
  double ins_only_time_s() const;
};

// The flight of a plan path: positions from its node indices, modes of each node, guidance
// references from the plan nodes (a wall under wall following; the availability maps' when a
// node has none), landmarks visible from each leg's end node.
// Refuses a path that fails `evaluate_path` under the plan's own execution model (the plan does not
// belong to this scenario, or is broken) and a scenario with the bias state (the simulation flies
// the 6-state filter only).
// `start`: the belief at the path's first node of a plan made in flight (its replan block,
// pipeline/replan.h: start_state_of), which the re-evaluation and the predictions start from;
// null: P_start at the scenario's start.
Result<Flight> flight_from_plan(const PlanningSession& session, const PlanPath& path,
                                ExecutionModelKind plan_model, std::string name,
                                const StartState* start = nullptr);

// Recomputes the predictions (nodes, corridor) of `flight` from its legs, after they were
// edited (the replanning simulation degrades the modes a vehicle blind to an event loses), from
// `start` or P_start. The node indices are kept.
void repredict(const PlanningSession& session, Flight& flight, const StartState* start = nullptr);

// A plan node's reference for the leg into it wins over the availability maps' (they should be
// the same wall): sets `leg.reference` to `reference` when that is one of the leg's guidance
// mode, which needs one; leaves the leg as it is otherwise.
void use_plan_reference(const std::optional<GuidanceReference>& reference, FlightLeg& leg);

// The flight of arbitrary steps (tests, the baseline): guidance references and landmarks from the
// availability maps. No safety or availability check other than a reference being found for a
// guidance mode that needs one ("no wall to follow on the leg into node ...").
Result<Flight> flight_from_steps(const PlanningSession& session, std::span<const PathStep> steps,
                                 std::string name);

}  // namespace corridor
