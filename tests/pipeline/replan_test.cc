// Replanning in flight (issue 18): the repair keeps the rest of a plan exactly, GPS loss in the
// canyon moves the plan onto wall following or vision, the new plan starts at node K with its
// belief and flies in the simulation; contingency plans report their fallback share.
#include "corridor/pipeline/replan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/contingency.h"
#include "corridor/simulation/event_flight.h"

namespace corridor {
namespace {

const PlanningSession& canyon() {
  static const PlanningSession session(
      *load_scenario(std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/canyon.yaml"));
  return session;
}

const Plan& canyon_plan() {
  static const Plan plan = [] {
    PlannerOptions options;
    options.modes = *parse_mode_set("TEST4");
    return canyon().plan(options);
  }();
  return plan;
}

double relative(const Mat6& a, const Mat6& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1e-300);
}

bool uses_gps(const PlanPath& path, std::size_t from) {
  for (std::size_t i = from + 1; i < path.nodes.size(); ++i) {
    if (path.nodes[i].navigation == NavigationMode::kGps) return true;
  }
  return false;
}

TEST(Replan, NoObservationKeepsTheRestOfThePlan) {
  const Plan& plan = canyon_plan();
  ASSERT_EQ(plan.status, PlanStatus::kFound);
  const ReplanSession replanner(canyon());
  const std::size_t n = plan.smoothed.nodes.size();
  ASSERT_GE(n, 4u);
  for (std::size_t k : {std::size_t(0), std::size_t(1), n / 2, n - 2}) {
    ReplanRequest request;
    request.at_node = k;
    Result<ReplanResult> r = replanner.replan(plan, request);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->kept);
    const PlanPath& out = r->plan.smoothed;
    ASSERT_EQ(out.nodes.size(), n - k) << "k = " << k;
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
      const PlanNode& a = plan.smoothed.nodes[k + i];
      const PlanNode& b = out.nodes[i];
      EXPECT_EQ(a.index, b.index);
      if (i > 0) {
        EXPECT_EQ(a.navigation, b.navigation);
        EXPECT_EQ(a.guidance, b.guidance);
      }
      // The same propagation from the same full belief: equal to rounding.
      EXPECT_LT(relative(a.P, b.P), 1e-9) << "node " << k + i;
      EXPECT_LT(relative(a.E, b.E), 1e-9) << "node " << k + i;
      EXPECT_NEAR(a.t_s, b.t_s, 1e-9);
    }
    // The rest's cost is the plan's less the prefix's, within 1e-9 relative.
    const std::vector<PathStep> steps = steps_of(plan.smoothed);
    const PathEvaluation prefix =
        evaluate_path(canyon().context(), std::span<const PathStep>(steps.data(), k + 1),
                      ExecutionModelKind::kJoint);
    ASSERT_TRUE(prefix.valid);
    EXPECT_NEAR(out.cost_m3, plan.smoothed.cost_m3 - prefix.path.cost_m3,
                1e-9 * plan.smoothed.cost_m3);
  }
}

TEST(Replan, SearchingWithoutObservationFindsNoWorsePlanOnTheCanyon) {
  // The searched plan from K need not be the kept one (the planner keeps one label per state and
  // smooths), but on the canyon it is within 1 % of the kept rest: the reused cost-to-go is a
  // valid heuristic from a start in flight.
  const Plan& plan = canyon_plan();
  const ReplanSession replanner(canyon());
  ReplanRequest request;
  request.at_node = 1;
  Result<ReplanResult> kept = replanner.replan(plan, request);
  request.keep_valid_remainder = false;
  Result<ReplanResult> searched = replanner.replan(plan, request);
  ASSERT_TRUE(kept && searched);
  EXPECT_FALSE(searched->kept);
  ASSERT_EQ(searched->plan.status, PlanStatus::kFound);
  EXPECT_LT(searched->plan.smoothed.cost_m3, 1.01 * kept->plan.smoothed.cost_m3);
  EXPECT_EQ(searched->plan.smoothed.nodes.front().index, plan.smoothed.nodes[1].index);
}

TEST(Replan, GpsLostInTheCanyonSwitchesToWallFollowingOrVision) {
  const Plan& plan = canyon_plan();
  const ReplanSession replanner(canyon());
  // The first node from which the rest of the plan still uses GPS somewhere.
  const std::size_t k = 1;
  ASSERT_TRUE(uses_gps(plan.smoothed, k)) << "the canyon plan should fly GPS after node 1";
  ReplanRequest request;
  request.at_node = k;
  request.observations = *parse_observations("gps-lost");
  Result<ReplanResult> r = replanner.replan(plan, request);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->kept);
  const Plan& out = r->plan;
  ASSERT_EQ(out.status, PlanStatus::kFound) << out.message;
  EXPECT_FALSE(uses_gps(out.smoothed, 0));
  EXPECT_FALSE(uses_gps(out.raw, 0));
  // Where the original flew GPS (after K), the new plan's nearest node flies wall following or
  // a vision mode.
  for (std::size_t i = k + 1; i < plan.smoothed.nodes.size(); ++i) {
    if (plan.smoothed.nodes[i].navigation != NavigationMode::kGps) continue;
    const Vec3& p = plan.smoothed.nodes[i].position;
    const PlanNode* nearest = nullptr;
    for (const PlanNode& node : out.raw.nodes) {
      if (node.navigation &&
          (nearest == nullptr || (node.position - p).norm() < (nearest->position - p).norm())) {
        nearest = &node;
      }
    }
    ASSERT_NE(nearest, nullptr);
    EXPECT_TRUE(nearest->guidance == GuidanceMode::kWallFollowing ||
                nearest->navigation == NavigationMode::kOpticalFlow ||
                nearest->navigation == NavigationMode::kLandmark)
        << "at " << p.transpose();
  }
  // It re-evaluates in the world of its observations, from its own start.
  AvailabilityMaps maps = canyon().availability();
  apply_observation(request.observations[0], canyon().scenario(), Vec3::Zero(), maps);
  const std::optional<StartState> start = start_state_of(out);
  ASSERT_TRUE(start);
  const PlanningContext& base = canyon().context();
  const PlanningContext context{base.scenario, base.map,        maps,   base.safety,
                                base.cost,     base.cost_to_go, &*start};
  const PathEvaluation again =
      evaluate_path(context, steps_of(out.smoothed), ExecutionModelKind::kJoint);
  ASSERT_TRUE(again.valid) << again.problem;
  EXPECT_NEAR(again.path.cost_m3, out.smoothed.cost_m3, 1e-9 * out.smoothed.cost_m3);
}

TEST(Replan, PreparedReplanIsReturnedOnlyForItsNodeAndObservations) {
  const Plan& plan = canyon_plan();
  const ReplanSession replanner(canyon());
  ReplanRequest request;
  request.at_node = 1;
  request.observations = *parse_observations("gps-lost");
  Result<ReplanResult> ahead = replanner.replan(plan, request);
  ASSERT_TRUE(ahead) << ahead.error().message;
  ASSERT_FALSE(ahead->kept || ahead->prepared);
  request.prepared = &ahead->plan;
  Result<ReplanResult> used = replanner.replan(plan, request);
  ASSERT_TRUE(used);
  EXPECT_TRUE(used->prepared);
  EXPECT_EQ(used->plan.stats.expanded, ahead->plan.stats.expanded);  // no search of its own
  Plan a = ahead->plan, b = used->plan;
  a.stats.time_ms = b.stats.time_ms = 0.0;
  EXPECT_EQ(plan_to_json(a), plan_to_json(b));
  // Another observation, another node, another belief: searched (or kept), never the prepared.
  ReplanRequest other = request;
  other.observations = *parse_observations("gps-lost,mode-failed:optical_flow");
  Result<ReplanResult> searched = replanner.replan(plan, other);
  ASSERT_TRUE(searched);
  EXPECT_FALSE(searched->prepared);
  EXPECT_FALSE(uses_gps(searched->plan.smoothed, 0));
  for (std::size_t i = 1; i < searched->plan.smoothed.nodes.size(); ++i) {
    EXPECT_NE(searched->plan.smoothed.nodes[i].navigation, NavigationMode::kOpticalFlow);
  }
  other = request;
  other.at_node = 2;
  Result<ReplanResult> elsewhere = replanner.replan(plan, other);
  ASSERT_TRUE(elsewhere);
  EXPECT_FALSE(elsewhere->prepared);
  other = request;
  Result<StartState> belief = replanner.belief_at(plan, 1);
  ASSERT_TRUE(belief);
  other.belief = *belief;
  other.belief->E *= 1.5;
  Result<ReplanResult> wider = replanner.replan(plan, other);
  ASSERT_TRUE(wider);
  EXPECT_FALSE(wider->prepared);
  // A prepared proof that nothing is left (INS and waypoints only: the canyon cannot be flown).
  ReplanRequest none = request;
  none.prepared = nullptr;
  none.observations = *parse_observations(
      "gps-lost,mode-failed:optical_flow,mode-failed:landmark,mode-failed:wall_following");
  Result<ReplanResult> no_path = replanner.replan(plan, none);
  ASSERT_TRUE(no_path);
  ASSERT_EQ(no_path->plan.status, PlanStatus::kNoPath);
  none.prepared = &no_path->plan;
  Result<ReplanResult> proved = replanner.replan(plan, none);
  ASSERT_TRUE(proved);
  EXPECT_TRUE(proved->prepared);
  EXPECT_EQ(proved->plan.status, PlanStatus::kNoPath);
  none.belief = *belief;  // reported: the proof cannot be checked against it
  Result<ReplanResult> reported = replanner.replan(plan, none);
  ASSERT_TRUE(reported);
  EXPECT_FALSE(reported->prepared);
  EXPECT_EQ(reported->plan.status, PlanStatus::kNoPath);
}

TEST(Replan, NewPlanStartsAtNodeKWithItsBeliefAndReadsBack) {
  const Plan& plan = canyon_plan();
  const ReplanSession replanner(canyon());
  const std::size_t k = 2;
  ReplanRequest request;
  request.at_node = k;
  request.observations = *parse_observations("gps-lost,wall-missing:radius=4");
  Result<ReplanResult> r = replanner.replan(plan, request);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->plan.status, PlanStatus::kFound) << r->plan.message;
  const PlanNode& first = r->plan.smoothed.nodes.front();
  const PlanNode& at_k = plan.smoothed.nodes[k];
  EXPECT_EQ(first.index, at_k.index);
  EXPECT_EQ(first.position, at_k.position);
  EXPECT_LT(relative(at_k.P, first.P), 1e-12);
  EXPECT_LT(relative(at_k.E, first.E), 1e-12);
  EXPECT_DOUBLE_EQ(first.t_s, at_k.t_s);
  EXPECT_FALSE(first.navigation.has_value());
  EXPECT_EQ(r->plan.raw.nodes.front().index, at_k.index);

  // The file round-trips, with the replan block; the wall-missing centre is recorded.
  Result<Plan> back = parse_plan(plan_to_json(r->plan), "new.json");
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_TRUE(back->replan);
  EXPECT_EQ(back->replan->from_node, k);
  ASSERT_EQ(back->replan->observations.size(), 2u);
  EXPECT_EQ(back->replan->observations[0], "gps-lost");
  EXPECT_NE(back->replan->observations[1].find("near="), std::string::npos);
  EXPECT_EQ(back->replan->C, r->plan.replan->C);
  EXPECT_EQ(plan_to_json(*back), plan_to_json(r->plan));

  // A replan of the replan keeps the older observations and starts from its node 1.
  ReplanRequest again;
  again.at_node = 1;
  Result<ReplanResult> r2 = replanner.replan(*back, again);
  ASSERT_TRUE(r2) << r2.error().message;
  EXPECT_TRUE(r2->kept);
  EXPECT_EQ(r2->plan.replan->observations.size(), 2u);
  EXPECT_FALSE(uses_gps(r2->plan.smoothed, 0));
  EXPECT_LT(relative(back->smoothed.nodes[1].E, r2->plan.smoothed.nodes.front().E), 1e-9);

  // The simulation flies it from its own start.
  SimulationOptions sim;
  sim.runs = 20;
  Result<EventFlightReport> flown = fly_with_events(canyon(), *back, {}, sim);
  ASSERT_TRUE(flown) << flown.error().message;
  EXPECT_EQ(flown->replanned.flight.nodes.size(), back->smoothed.nodes.size());
  EXPECT_LT(relative(flown->replanned.flight.nodes.back().E_joint, back->smoothed.nodes.back().E),
            1e-6);
}

TEST(Replan, BadNodeAndBadObservationAreRefused) {
  const Plan& plan = canyon_plan();
  const ReplanSession replanner(canyon());
  const std::size_t n = plan.smoothed.nodes.size();
  ReplanRequest request;
  request.at_node = n - 1;
  Result<ReplanResult> goal = replanner.replan(plan, request);
  ASSERT_FALSE(goal);
  EXPECT_NE(goal.error().message.find("is the goal"), std::string::npos) << goal.error().message;
  request.at_node = n + 3;
  Result<ReplanResult> beyond = replanner.replan(plan, request);
  ASSERT_FALSE(beyond);
  EXPECT_NE(beyond.error().message.find("beyond"), std::string::npos);
  request.at_node = 1;
  request.observations = *parse_observations("landmark-missing:0");  // canyon has none
  Result<ReplanResult> landmark = replanner.replan(plan, request);
  ASSERT_FALSE(landmark);
  EXPECT_NE(landmark.error().message.find("landmark"), std::string::npos);
  // A plan whose beliefs are not this scenario's.
  Plan edited = plan;
  edited.smoothed.nodes[2].E *= 2.0;
  request.observations.clear();
  request.at_node = 2;
  Result<ReplanResult> foreign = replanner.replan(edited, request);
  ASSERT_FALSE(foreign);
  EXPECT_NE(foreign.error().message.find("not what its path predicts"), std::string::npos);
}

TEST(Replan, EventFlightReplansWhereTheBlindVehicleDegrades) {
  const Plan& plan = canyon_plan();
  Observation gps = *parse_observation("gps-lost");
  gps.t_s = 4.0;
  SimulationOptions sim;
  sim.runs = 60;
  Result<EventFlightReport> r = fly_with_events(canyon(), plan, std::vector<Observation>{gps}, sim);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->replans.size(), 1u);
  EXPECT_EQ(r->replans[0].outcome, "replanned");
  // The blind vehicle flies the plan's GPS legs INS-only: more INS time than planned.
  Result<Flight> planned =
      flight_from_plan(canyon(), plan.smoothed, ExecutionModelKind::kJoint, "plan");
  ASSERT_TRUE(planned);
  EXPECT_GT(r->blind.flight.ins_only_time_s(), planned->ins_only_time_s());
  EXPECT_EQ(r->blind.flight.legs.size(), planned->legs.size());
  // From the node where the loss took effect on, no GPS leg; before it, the plan's own.
  const std::size_t k = r->replans[0].at_node;
  for (std::size_t l = 0; l < r->replanned.flight.legs.size(); ++l) {
    if (l < k) {
      EXPECT_EQ(r->replanned.flight.legs[l].navigation, plan.smoothed.nodes[l + 1].navigation);
    } else {
      EXPECT_NE(r->replanned.flight.legs[l].navigation, NavigationMode::kGps);
    }
  }
  EXPECT_LE(r->replanned.collisions, r->blind.collisions);
  EXPECT_EQ(r->replanned.runs, 60u);
  EXPECT_GT(r->blind.cost_m3, 0.0);
}

TEST(Contingency, FallbackShareAndChoiceWithinTolerance) {
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST4");
  const Plan& plan = canyon_plan();
  const std::vector<bool> fallback =
      fallback_nodes(canyon().context(), plan.smoothed, ExecutionModelKind::kJoint);
  ASSERT_EQ(fallback.size(), plan.smoothed.nodes.size());
  // In the open at 30 m, a vehicle that knows where it is (1 cm) can descend INS-only; one
  // whose E is 10 m (std) in every axis cannot.
  const LatticeGeometry& g = canyon().map().geometry();
  PlanPath open;
  open.nodes.emplace_back().index = *g.nearest(Vec3(0, -30, 30));
  for (const double variance : {1e-4, 100.0}) {
    StartState known;
    known.node = open.nodes[0].index;
    known.P = Eigen::MatrixXd::Identity(6, 6) * variance;
    known.E = Mat6::Identity() * variance;
    PlanningContext at = canyon().context();
    at.start = &known;
    const std::vector<bool> down = fallback_nodes(at, open, ExecutionModelKind::kJoint);
    ASSERT_EQ(down.size(), 1u);
    EXPECT_EQ(down[0], variance < 1.0) << "variance " << variance;
  }
  const Plan zero = choose_contingency_plan(canyon(), options, plan, {0.0, 3});
  ASSERT_TRUE(zero.contingency);
  Plan without_contingency = zero;
  without_contingency.contingency.reset();
  EXPECT_EQ(plan_to_json(without_contingency), plan_to_json(plan));
  EXPECT_DOUBLE_EQ(zero.contingency->fallback_share, fallback_share(fallback));
  // On the canyon the cheapest plan keeps a fallback at 2 of its 10 nodes; within the default
  // 10 % the contingency search finds a different plan with more than twice that share.
  const Plan chosen = choose_contingency_plan(canyon(), options, plan, {0.10, 4});
  ASSERT_TRUE(chosen.contingency);
  EXPECT_EQ(chosen.contingency->candidates, 5u);
  EXPECT_NEAR(zero.contingency->fallback_share, 0.2, 1e-12);
  EXPECT_GT(chosen.contingency->fallback_share, 2.0 * zero.contingency->fallback_share);
  EXPECT_NE(plan_to_json(chosen), plan_to_json(zero));
  EXPECT_GT(chosen.smoothed.cost_m3, plan.smoothed.cost_m3);
  EXPECT_LE(chosen.smoothed.cost_m3, 1.10 * plan.smoothed.cost_m3 * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(chosen.contingency->fallback_share,
                   fallback_share(fallback_nodes(canyon().context(), chosen.smoothed,
                                                 ExecutionModelKind::kJoint)));
  // The chosen plan flies in the unedited world.
  EXPECT_TRUE(
      evaluate_path(canyon().context(), steps_of(chosen.smoothed), ExecutionModelKind::kJoint)
          .valid);
}

}  // namespace
}  // namespace corridor
