// The event-aware cost-to-go of a replan (src/pipeline/drift_bound.h): its INS drift floors are
// floors of real chains, the replan with it finds the plain replan's plan (same path, same cost,
// same numbers) where it removes nodes, and a replan past the drift is no_path at once, as the
// plain replan is after its whole search.
#include "pipeline/drift_bound.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/replan.h"
#include "corridor/search/edge_evaluator.h"

namespace corridor {
namespace {

struct Case {
  std::unique_ptr<PlanningSession> session;
  Plan plan;
};

const Case& scenario(const std::string& name) {
  static std::map<std::string, Case> cases;
  Case& c = cases[name];
  if (!c.session) {
    c.session = std::make_unique<PlanningSession>(
        *load_scenario(std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml"));
    PlannerOptions options;
    options.modes = *parse_mode_set("TEST4");
    c.plan = c.session->plan(options);
  }
  return c;
}

ReplanRequest request_at(std::size_t k, const std::string& events, bool bound) {
  ReplanRequest request;
  request.at_node = k;
  request.observations = *parse_observations(events);
  request.drift_bound = bound;
  return request;
}

void expect_same_path(const PlanPath& a, const PlanPath& b) {
  EXPECT_EQ(a.cost_m3, b.cost_m3);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].index, b.nodes[i].index) << "node " << i;
    EXPECT_EQ(a.nodes[i].navigation, b.nodes[i].navigation) << "node " << i;
    EXPECT_EQ(a.nodes[i].guidance, b.nodes[i].guidance) << "node " << i;
    EXPECT_EQ(a.nodes[i].E, b.nodes[i].E) << "node " << i;
  }
}

// The floors against INS waypoint chains of lattice moves: every chain of d edges ends with
// E_X >= sigma2(d) I, from the replan's own belief at K or from J = 0; the chain of the
// shortest move from J = 0 comes within a per cent of the floor (it is what the floor is made of).
TEST(DriftBound, FloorsHoldForRandomInsChains) {
  const Case& c = scenario("wall");
  ASSERT_EQ(c.plan.status, PlanStatus::kFound);
  const ReplanSession replanner(*c.session);
  const std::size_t k = 2;
  Result<StartState> start = replanner.belief_at(c.plan, k);
  ASSERT_TRUE(start) << start.error().message;
  start->node = c.plan.smoothed.nodes[k].index;
  AvailabilityMaps maps = c.session->availability();
  const Result<std::vector<Observation>> observed =
      parse_observations("gps-lost,mode-failed:optical_flow");
  ASSERT_TRUE(observed);
  for (const Observation& o : *observed) {
    apply_observation(o, c.session->scenario(), Vec3::Zero(), maps);
  }
  const PlanningContext& base = c.session->context();
  const PlanningContext context{base.scenario, base.map,        maps,   base.safety,
                                base.cost,     base.cost_to_go, &*start};
  const ModeSet modes = parse_mode_set("TEST4")->intersect(c.session->scenario().modes);
  const auto bound = internal::drift_bound(context, modes, ExecutionModelKind::kJoint);
  ASSERT_TRUE(bound);
  ASSERT_EQ(bound->sigma2_m2.size(), std::size_t(internal::kDriftDepth) + 1);
  EXPECT_EQ(bound->sigma2_m2[0], 0.0);
  // INS from J = 0 in the benchmark's noise: at most centimetres after one short edge (the
  // margin of the induction may leave 0), metres after ten, tens of metres after thirty
  // (accel_std 1 m/s^2).
  EXPECT_LT(bound->sigma2_m2[1], 0.05 * 0.05);
  EXPECT_GT(bound->sigma2_m2[10], 1.0);
  EXPECT_GT(bound->sigma2_m2[30], 100.0);
  for (std::size_t d = 1; d < bound->sigma2_m2.size(); ++d) {
    EXPECT_GE(bound->sigma2_m2[d], bound->sigma2_m2[d - 1]) << "d = " << d;
  }

  internal::EdgeEvaluator<6> evaluator(context, ExecutionModelKind::kJoint);
  const LatticeGeometry& g = context.geometry();
  std::mt19937 random(7);
  std::uniform_int_distribution<int> step(-1, 1);
  for (int chain = 0; chain < 21; ++chain) {
    const bool shortest = chain == 20;  // +x moves of 2 m, the wall's shortest
    Belief<6> belief = chain % 2 == 0 ? Belief<6>{} : evaluator.initial_belief();
    NodeIndex at{10, 10, 4};
    for (std::size_t d = 1; d <= 12; ++d) {
      NodeIndex next = shortest ? NodeIndex{at.i + 1, at.j, at.k} : at;
      while (next == at || !g.contains(next)) {
        next = {at.i + step(random), at.j + step(random), at.k + step(random)};
      }
      evaluator.propagate_along(g.id(at), g.id(next), NavigationMode::kIns, GuidanceMode::kWaypoint,
                                std::nullopt, belief);
      at = next;
      const Mat3 E_X = belief.E.topLeftCorner<3, 3>();
      const double smallest =
          Eigen::SelfAdjointEigenSolver<Mat3>(E_X, Eigen::EigenvaluesOnly).eigenvalues()(0);
      EXPECT_GE(smallest, bound->sigma2_m2[d]) << "chain " << chain << ", edge " << d;
      if (shortest && d >= 4) {
        EXPECT_LE(smallest, 1.05 * bound->sigma2_m2[d]) << "edge " << d;
      }
    }
  }
}

// GPS lost and optical flow failed on the wall: the goal lies past what INS alone can reach, so
// the replan is no_path after one expansion; the plain replan proves the same by its search.
TEST(DriftBound, NoPathPastTheDriftAtOnce) {
  const Case& c = scenario("wall");
  ASSERT_EQ(c.plan.status, PlanStatus::kFound);
  const ReplanSession replanner(*c.session);
  const std::string events = "gps-lost,mode-failed:optical_flow";
  Result<ReplanResult> fast = replanner.replan(c.plan, request_at(2, events, true));
  Result<ReplanResult> plain = replanner.replan(c.plan, request_at(2, events, false));
  ASSERT_TRUE(fast) << fast.error().message;
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->plan.status, PlanStatus::kNoPath);
  EXPECT_GT(plain->plan.stats.expanded, 1000u);
  EXPECT_FALSE(plain->drift_bound);
  EXPECT_EQ(fast->plan.status, PlanStatus::kNoPath);
  EXPECT_EQ(fast->plan.reason, plain->plan.reason);
  EXPECT_TRUE(fast->drift_bound);
  EXPECT_GE(fast->drift_blocked_nodes, 1u);
  EXPECT_EQ(fast->plan.stats.expanded, 1u);
}

// The replan with the bound and the plain replan (S-only table) after GPS loss at the node a
// third along the TEST4 plan: the same raw and smoothed paths, bit for bit.
void expect_plain_replans_plan(const std::string& name, bool bound_used) {
  const Case& c = scenario(name);
  ASSERT_EQ(c.plan.status, PlanStatus::kFound);
  const ReplanSession replanner(*c.session);
  const std::size_t k = c.plan.smoothed.nodes.size() / 3;
  Result<ReplanResult> fast = replanner.replan(c.plan, request_at(k, "gps-lost", true));
  Result<ReplanResult> plain = replanner.replan(c.plan, request_at(k, "gps-lost", false));
  ASSERT_TRUE(fast) << fast.error().message;
  ASSERT_TRUE(plain) << plain.error().message;
  ASSERT_EQ(plain->plan.status, PlanStatus::kFound);
  ASSERT_EQ(fast->plan.status, PlanStatus::kFound);
  EXPECT_EQ(fast->drift_bound, bound_used);
  EXPECT_EQ(fast->drift_blocked_nodes > 0, bound_used);
  expect_same_path(fast->plan.raw, plain->plan.raw);
  expect_same_path(fast->plan.smoothed, plain->plan.smoothed);
  EXPECT_LE(fast->plan.stats.expanded, plain->plan.stats.expanded);
}

// On the field the bound removes INS-only nodes no belief fits.
TEST(DriftBound, SamePlanAsThePlainReplanOnTheField) { expect_plain_replans_plan("field", true); }

// On the canyon no node is removed: the table is not built and the search is the plain one.
TEST(DriftBound, SamePlanAsThePlainReplanOnTheCanyon) {
  expect_plain_replans_plan("canyon", false);
}

}  // namespace
}  // namespace corridor
