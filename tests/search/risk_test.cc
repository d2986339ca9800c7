// The chance constraint's pieces (issue 17, docs/model.md section 8b): the chi-square tail
// against the library's own chi-square distribution function, the deviation bound, the
// Clopper-Pearson interval against closed forms, Rice's up-crossing rate against its closed
// forms, the half-space bound over flat ground (exact at an instant, no second entry on the same
// face), and the risk-bounded search's answer to a limit no route (or the start itself) can meet.
#include "corridor/search/risk.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "../support/scenarios.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/edge_evaluator.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/simulation/statistics.h"

namespace corridor {
namespace {

Plan plan_with_risk(const PlanningSession& session, double risk) {
  PlannerOptions bounded;
  bounded.modes = *parse_mode_set("TEST1");
  bounded.risk = risk;
  return session.plan(bounded);
}

TEST(Risk, ChiSquareTailIsOneMinusTheDistributionFunction) {
  for (const double x : {0.1, 1.0, 4.0, 7.81, 16.0, 30.0}) {
    EXPECT_NEAR(chi_square3_tail(x), 1.0 - chi_square_cdf(x, 3.0), 1e-12) << x;
  }
  EXPECT_EQ(chi_square3_tail(0.0), 1.0);
  EXPECT_EQ(chi_square3_tail(-1.0), 1.0);
}

TEST(Risk, DeviationBoundUsesTheLargestAxis) {
  const Mat3 E = Vec3(1.0, 4.0, 0.25).asDiagonal();  // sigma_max = 2 m
  // P(|e| >= 6) <= Q_3(36 / 4) = Q_3(9).
  EXPECT_NEAR(deviation_probability_bound(E, 6.0), 1.0 - chi_square_cdf(9.0, 3.0), 1e-12);
  EXPECT_EQ(deviation_probability_bound(E, 0.0), 1.0);
  EXPECT_EQ(deviation_probability_bound(Mat3::Zero(), 1.0), 0.0);
}

TEST(Risk, ClopperPearsonMatchesClosedForms) {
  // k = 0: the high end is 1 - (alpha / 2)^(1 / n).
  const Interval zero = clopper_pearson_interval(0, 10000);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, 1.0 - std::pow(0.025, 1.0 / 10000.0), 1e-12);
  // k = n: the low end is (alpha / 2)^(1 / n).
  const Interval all = clopper_pearson_interval(20, 20);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, std::pow(0.025, 1.0 / 20.0), 1e-12);
  // n = 1, k = 0 and 1 (the binomial is Bernoulli): high 0.975, low 0.025.
  EXPECT_NEAR(clopper_pearson_interval(0, 1).high, 0.975, 1e-12);
  EXPECT_NEAR(clopper_pearson_interval(1, 1).low, 0.025, 1e-12);
  const Interval cp = clopper_pearson_interval(5, 2000);
  EXPECT_LT(cp.low, 5.0 / 2000.0);
  EXPECT_GT(cp.high, 5.0 / 2000.0);
  // The high end is where P(Bin(n, p) <= k) is alpha / 2.
  EXPECT_NEAR(binomial_cdf(5, 2000, cp.high), 0.025, 1e-9);
  EXPECT_NEAR(binomial_cdf(1, 2, 0.5), 0.75, 1e-15);
}

TEST(Risk, UpcrossingRateIsRicesFormula) {
  // Stationary, level fixed, z and z' uncorrelated: nu = sigma_dz / (2 pi sigma_z)
  // exp(-c^2 / (2 sigma_z^2)).
  const double sz = 2.0, sdz = 0.4, c = 6.0;
  EXPECT_NEAR(upcrossing_rate(c, 0.0, sz * sz, sdz * sdz, 0.0),
              sdz / (2.0 * std::numbers::pi * sz) * std::exp(-c * c / (2.0 * sz * sz)), 1e-15);
  // A level that approaches at speed v with z' = 0: every path through the level crosses it,
  // nu = v phi(c / sigma_z) / sigma_z.
  const double v = 1.5;
  EXPECT_NEAR(upcrossing_rate(c, -v, sz * sz, 0.0, 0.0),
              v * std::exp(-0.5 * 9.0) / std::sqrt(2.0 * std::numbers::pi) / sz, 1e-15);
  // Receding faster than z' can follow: almost nothing.
  EXPECT_LT(upcrossing_rate(c, 10.0, sz * sz, sdz * sdz, 0.0), 1e-30);
  EXPECT_NEAR(normal_tail(3.0), 0.0013498980316301, 1e-15);
  // Far in the lower tail of z' - c' the two terms of E[(z' - c')^+] nearly cancel, down to
  // subnormal numbers: the rate is never negative (a label's risk never decreases along an edge).
  for (int k = 0; k <= 1000; ++k) {
    const double receding = 30.0 + 0.01 * k;
    EXPECT_GE(upcrossing_rate(0.0, receding, 1.0, 1.0, 0.0), 0.0) << receding;
  }
}

// Over flat ground the half-space bound is exact at an instant: the start, 12 m up with a
// vertical sigma of 2 m and S's vertical semi-axis of 6 m, touches with Phi(-(12 - 6) / 2).
TEST(Risk, TheStartOverFlatGroundIsTheHalfSpaceTail) {
  Scenario s = testing::empty_scenario({21, 21, 6}, Vec3(2, 2, 3));
  s.start = Vec3(20, 2, 12);
  s.goal = Vec3(20, 38, 12);
  const PlanningSession session(std::move(s));
  const CollisionRiskBound bound(session.context());
  const Vec3 p(20, 20, 12);
  const EdgePlanes planes = bound.planes(p, p);
  ASSERT_EQ(planes.count, 1);
  EXPECT_NEAR(planes.planes[0].normal.z(), -1.0, 1e-7);  // the field is stored in float
  Mat6 E = Mat6::Zero();
  E.topLeftCorner<3, 3>() = Vec3(4.0, 4.0, 4.0).asDiagonal();
  E.bottomRightCorner<3, 3>() = Vec3(0.16, 0.16, 0.16).asDiagonal();
  // The field is stored in float: agreement to 1e-7.
  const std::array<Mat6, 2> hover{E, E};
  EXPECT_NEAR(bound.edge(p, p, 0.0, hover, nullptr), normal_tail(3.0), 1e-7);
  // Flying level over it for 1 s adds Rice's up-crossings (z' uncorrelated with z here),
  // and the same face on the next edge adds no second entry term.
  const Vec3 q = p + Vec3(0, 2, 0);
  const std::array<Mat6, 11> level_flight{E, E, E, E, E, E, E, E, E, E, E};
  EdgePlanes first;
  const double one = bound.edge(p, q, 1.0, level_flight, nullptr, &first);
  // Between lattice nodes the field's clearance is a lower bound (11 m midway, not 12).
  const double level = first.clearance_m - 6.0;
  EXPECT_NEAR(first.clearance_m, 11.0, 1e-4);  // the field is stored in float
  const double rice = upcrossing_rate(level, 0.0, 4.0, 0.16, 0.0);
  EXPECT_NEAR(one, normal_tail(level / 2.0) + rice, 1e-7);
  EXPECT_NEAR(bound.edge(q, q + Vec3(0, 2, 0), 1.0, level_flight, &first), rice, 1e-7);
  // Limits below the start's own bound have no plan, and the message says why.
  const Plan none = plan_with_risk(session, 1e-3);
  EXPECT_EQ(none.status, PlanStatus::kNoPath);
  EXPECT_NE(none.message.find("the start alone"), std::string::npos) << none.message;
  EXPECT_NE(none.message.find("0.00135"), std::string::npos) << none.message;
}

TEST(Risk, ALimitTheBoundCannotMeetIsNoPath) {
  Scenario s = testing::empty_scenario({21, 21, 6}, Vec3(2, 2, 3));
  s.start = Vec3(20, 2, 12);
  s.goal = Vec3(20, 38, 12);
  const PlanningSession session(std::move(s));
  const Plan p = plan_with_risk(session, 1e-12);
  EXPECT_EQ(p.status, PlanStatus::kNoPath);
  EXPECT_NE(p.message.find("risk limit"), std::string::npos) << p.message;
}

// The risk is part of the path's evaluation: with collision_risk the path keeps every bit of its
// beliefs, each edge's bound is CollisionRiskBound::edge over E at the edge's start and after
// each of its traced sub-steps (recomputed here from the evaluator's traced propagation), the
// sum is the path's bound, and a path that fails a check has no bound.
TEST(Risk, PathEvaluationCarriesTheBoundOfEveryEdge) {
  Scenario s = testing::empty_scenario({21, 11, 6}, Vec3(2, 2, 3));
  s.boxes.push_back({Vec3(14, 0, 0), Vec3(26, 6, 15), Label::kBuilding});
  s.start = Vec3(2, 16, 12);
  s.goal = Vec3(38, 16, 12);
  const PlanningSession session(std::move(s));
  const PlanningContext& context = session.context();
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST1");
  options.smooth = false;
  const Plan plan = session.plan(options);
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  const std::vector<PathStep> steps = steps_of(plan.raw);
  ASSERT_GE(steps.size(), 10u);

  const ExecutionModelKind kind = ExecutionModelKind::kJoint;
  const PathEvaluation plain = evaluate_path(context, steps, kind);
  PathEvaluationOptions with_risk;
  with_risk.collision_risk = true;
  const PathEvaluation risky = evaluate_path(context, steps, kind, with_risk);
  ASSERT_TRUE(plain.valid && risky.valid) << risky.problem;
  EXPECT_TRUE(plain.risk_per_edge.empty());
  EXPECT_EQ(plain.risk_bound, 0.0);
  ASSERT_EQ(risky.path.nodes.size(), plain.path.nodes.size());
  for (std::size_t k = 0; k < plain.path.nodes.size(); ++k) {
    EXPECT_EQ(risky.path.nodes[k].P, plain.path.nodes[k].P) << k;
    EXPECT_EQ(risky.path.nodes[k].E, plain.path.nodes[k].E) << k;
  }
  EXPECT_EQ(risky.path.cost_m3, plain.path.cost_m3);

  const LatticeGeometry& g = context.geometry();
  const CollisionRiskBound bound(context);
  internal::EdgeEvaluator<6> evaluator(context, kind);
  Belief<6> belief = evaluator.initial_belief();
  ASSERT_EQ(risky.risk_per_edge.size(), steps.size() - 1);
  EdgePlanes previous;
  double sum = 0.0;
  for (std::size_t e = 1; e < steps.size(); ++e) {
    const NodeId a = g.id(steps[e - 1].node), b = g.id(steps[e].node);
    std::vector<Belief<6>> sub_steps;
    Belief<6> traced = belief;
    ASSERT_TRUE(evaluator.propagate(a, b, steps[e].navigation, steps[e].guidance, traced, nullptr,
                                    &sub_steps));
    std::vector<Mat6> E{belief.E};
    for (const Belief<6>& sub : sub_steps) E.push_back(sub.E);
    ASSERT_GE(E.size(), 2u);
    const Vec3 pa = g.position(a), pb = g.position(b);
    EdgePlanes here;
    const double duration_s = (pb - pa).norm() / context.scenario.vehicle.speed;
    const EdgePlanes* before = e == 1 ? nullptr : &previous;
    const double expected = bound.edge(pa, pb, duration_s, E, before, &here);
    // The risk search's shortcuts: the move's faces handed in change no bit of the bound, and
    // the entry terms, known from the edge's first sample alone, never exceed it (the start's
    // term makes the first edge's positive).
    const EdgePlanes faces = bound.planes(pa, pb);
    EXPECT_EQ(bound.edge(pa, pb, duration_s, E, before, nullptr, &faces), expected) << e;
    EdgeEntryTerms terms;
    const double least = bound.entry_bound(pa, pb, E.front(), before, faces, &terms);
    EXPECT_EQ(bound.entry_bound(pa, pb, E.front(), before, faces), least) << e;
    EXPECT_TRUE(terms.known) << e;
    // The terms handed back to edge() change no bit of the bound either.
    EXPECT_EQ(bound.edge(pa, pb, duration_s, E, before, nullptr, &faces, &terms), expected) << e;
    EXPECT_LE(least, expected) << "edge " << e;
    EXPECT_GE(least, 0.0) << "edge " << e;
    if (e == 1) {
      EXPECT_GT(least, 0.0);
    }
    previous = here;
    EXPECT_EQ(risky.risk_per_edge[e - 1], expected) << "edge " << e;
    sum += expected;
    ASSERT_TRUE(evaluator.propagate(a, b, steps[e].navigation, steps[e].guidance, belief));
  }
  EXPECT_EQ(risky.risk_bound, sum);
  EXPECT_GT(sum, 0.0);  // the building's face is near the path: not a vacuous zero
  const PathRisk via_bound = path_risk_bound(context, steps, kind);
  ASSERT_TRUE(via_bound.ok());
  EXPECT_EQ(via_bound.bound, sum);
  EXPECT_EQ(via_bound.per_edge, risky.risk_per_edge);

  // A path through the building is not flown, so it has no bound.
  std::vector<PathStep> through = {steps.front(), {g.nearest(Vec3(20, 4, 12)).value()}};
  const PathRisk refused = path_risk_bound(context, through, kind);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.problem.find("occupied"), std::string::npos) << refused.problem;
}

// A long edge (a smoothed shortcut) is charged in pieces no longer than a lattice move, each
// with the faces near it. One plane for the whole edge would carry a building's face at its far
// end back to its start, where E is widest (here a 2 m sigma that a fix has cut to 0.5 m by the
// time the building is near).
TEST(Risk, ALongEdgeIsChargedInPiecesWithTheFacesNearEach) {
  Scenario s = testing::empty_scenario({41, 66, 11}, Vec3(2, 2, 3));
  s.lattice.origin = Vec3(-40, -20, 0);
  s.boxes.push_back({Vec3(14, 70, 0), Vec3(40, 100, 30), Label::kBuilding});
  s.start = Vec3(0, 2, 15);
  s.goal = Vec3(0, 98, 15);
  const PlanningSession session(std::move(s));
  const CollisionRiskBound bound(session.context());
  const Vec3 a(0, 2, 15), b(0, 98, 15);
  const EdgePlanes whole = bound.planes(a, b);
  ASSERT_EQ(whole.count, 1);
  const RiskPlane& wall = whole.planes[0];
  EXPECT_GT(wall.normal.x(), 0.9);  // the building's face, not the ground 15 m below
  // 96 m in 32 sub-steps; the horizontal sigma falls from 2 m to 0.5 m over the first 8.
  std::vector<Mat6> samples;
  for (int j = 0; j <= 32; ++j) {
    const double sigma = j >= 8 ? 0.5 : 2.0 - 1.5 * j / 8.0;
    Mat6 E = Mat6::Zero();
    E.topLeftCorner<3, 3>() = Vec3(sigma * sigma, sigma * sigma, 0.25).asDiagonal();
    E.bottomRightCorner<3, 3>() = Vec3(0.01, 0.01, 0.01).asDiagonal();
    samples.push_back(E);
  }
  // What the wall's plane alone charges at the start, with a reach (7.5 m) below S's real extent
  // along its normal (7.9 m): a floor of the one-plane bound.
  const double one_plane_floor = normal_tail((wall.offset - wall.normal.dot(a) - 7.5) / 2.0);
  EXPECT_GT(one_plane_floor, 5e-4);
  EdgePlanes last;
  const double pieces = bound.edge(a, b, 27.4, samples, nullptr, &last);
  EXPECT_LT(pieces, 1e-2 * one_plane_floor);
  EXPECT_GT(pieces, 0.0);
  // `out` is the last piece's faces (the next edge's `previous`): 96 m in pieces of at most a
  // move, |(2, 2, 3)| = 4.12 m, make 24 pieces ending on the samples floor(k 32 / 24), so the
  // last one starts at sample 30.
  const EdgePlanes near_b = bound.planes(a + (b - a) * (30.0 / 32.0), b);
  ASSERT_EQ(last.count, near_b.count);
  EXPECT_EQ(last.clearance_m, near_b.clearance_m);
  EXPECT_EQ(last.planes[0].normal, near_b.planes[0].normal);
  // A lattice move is one piece: its faces are the move's own.
  const Vec3 c = a + Vec3(2, 2, 3);
  const std::vector<Mat6> move(12, samples.back());
  EdgePlanes move_planes;
  bound.edge(a, c, 1.2, move, nullptr, &move_planes);
  const EdgePlanes direct = bound.planes(a, c);
  EXPECT_EQ(move_planes.count, direct.count);
  EXPECT_EQ(move_planes.clearance_m, direct.clearance_m);
}

// Under a risk limit the smoother keeps a shortcut only when the whole path's bound stays
// within the limit: the smoothed plan is shorter than the raw one, costs no more, and its
// re-evaluated bound is within R.
TEST(Risk, SmoothingKeepsTheBoundWithinTheLimit) {
  auto scenario = load_scenario(std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/gap.yaml");
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST4");
  options.execution_model = ExecutionModelKind::kJoint;
  options.risk = 1e-2;
  const Plan plan = session.plan(options);
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  EXPECT_LT(plan.smoothed.nodes.size(), plan.raw.nodes.size());
  EXPECT_LE(plan.smoothed.cost_m3, plan.raw.cost_m3);
  ASSERT_TRUE(plan.stats.risk_bound.has_value());
  EXPECT_LE(*plan.stats.risk_bound, 1e-2);
  const PathRisk flown =
      path_risk_bound(session.context(), steps_of(plan.smoothed), options.execution_model);
  ASSERT_TRUE(flown.ok()) << flown.problem;
  EXPECT_EQ(flown.bound, *plan.stats.risk_bound);
  // The smoother's cheapest shortcuts (the 2-sigma plan's) break the limit here: GPS from the
  // start is cheaper than optical flow but leaves the start's height error, which the ground
  // face charges.
  PlannerOptions two_sigma = options;
  two_sigma.risk.reset();
  const Plan unbounded = session.plan(two_sigma);
  ASSERT_EQ(unbounded.status, PlanStatus::kFound);
  const PathRisk unbounded_risk =
      path_risk_bound(session.context(), steps_of(unbounded.smoothed), options.execution_model);
  ASSERT_TRUE(unbounded_risk.ok());
  EXPECT_GT(unbounded_risk.bound, 1e-2);
}

}  // namespace
}  // namespace corridor
