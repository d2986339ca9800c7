// SessionOptions injects the safety test and the cost objective (issue 15): a custom one changes
// the plan; the default is today's (the golden and determinism tests hold the bytes).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <utility>

#include "corridor/pipeline/planning_session.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

// A geofence the map does not hold: the box x in [-10, 34], y in [26, 34], every z.
struct KeepOut {
  Vec3 lo = Vec3(-10, 26, -100);
  Vec3 hi = Vec3(34, 34, 100);

  // Whether the segment [a, b] meets the box (slab test).
  bool meets(const Vec3& a, const Vec3& b) const {
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k) {
      const double d = b[k] - a[k];
      if (d == 0.0) {
        if (a[k] < lo[k] || a[k] > hi[k]) return false;
        continue;
      }
      double u = (lo[k] - a[k]) / d, v = (hi[k] - a[k]) / d;
      if (u > v) std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
      if (t0 > t1) return false;
    }
    return true;
  }
};

// The default test, and nothing inside the geofence.
class GeofencedSafetyTest final : public SafetyTest {
 public:
  explicit GeofencedSafetyTest(const OccupancyMap& map) : base_(map) {}
  bool posable(const Vec3& c, const Mat3& M) const override {
    return !fence_.meets(c, c) && base_.posable(c, M);
  }
  bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override {
    return !fence_.meets(a, b) && base_.traversable(a, M_a, b, M_b);
  }
  bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override {
    return !fence_.meets(a, b) && base_.sweep_clear(a, M_a, b, M_b);
  }

 private:
  DistanceFieldSafetyTest base_;
  KeepOut fence_;
};

// The tube volume plus a fixed charge on every edge through the geofence: a soft keep-out. The
// charge does not depend on the shapes and is >= 0, so the tube's heuristic stays admissible
// and consistent and the cost stays monotone in the shapes (safety/cost.h).
class GeofencedCost final : public CostObjective {
 public:
  explicit GeofencedCost(const Vec3& safety_distance) : base_(safety_distance) {}
  double edge_cost(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override {
    return base_.edge_cost(a, M_a, b, M_b) + (fence_.meets(a, b) ? kCharge : 0.0);
  }
  double heuristic(const Vec3& x, const Vec3& goal) const override {
    return base_.heuristic(x, goal);
  }
  static constexpr double kCharge = 1e9;  // m^3

 private:
  TubeVolumeCost base_;
  KeepOut fence_;
};

// 31 x 31 x 5 nodes at 2 m, no terrain, nothing occupied: the plan flies straight along x = 10.
Scenario open_field() {
  Scenario s = testing::empty_scenario({31, 31, 5}, Vec3(2, 2, 2));
  s.terrain_elevation = std::nullopt;
  s.start = Vec3(10, 2, 4);
  s.goal = Vec3(10, 58, 4);
  return s;
}

bool crosses_fence(const PlanPath& path) {
  const KeepOut fence;
  for (std::size_t i = 1; i < path.nodes.size(); ++i) {
    if (fence.meets(path.nodes[i - 1].position, path.nodes[i].position)) return true;
  }
  return false;
}

PlannerOptions test4() {
  PlannerOptions options;
  options.modes = parse_mode_set("TEST4").value();
  return options;
}

TEST(SessionOptions, DefaultIsTheDistanceFieldAndTubeVolume) {
  const PlanningSession session(open_field());
  const Plan plan = session.plan(test4());
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  EXPECT_TRUE(crosses_fence(plan.smoothed));
  // The straight line x = 10, z = 4: 56 m (nodes only where the modes change).
  EXPECT_NEAR(plan.smoothed.length_m, 56.0, 1e-9);
  for (const PlanNode& node : plan.smoothed.nodes) {
    EXPECT_EQ(node.position.x(), 10.0);
    EXPECT_EQ(node.position.z(), 4.0);
  }
}

TEST(SessionOptions, InjectedSafetyTestChangesThePlan) {
  SessionOptions options;
  options.safety_test = [](const OccupancyMap& map) {
    return std::make_unique<GeofencedSafetyTest>(map);
  };
  const PlanningSession session(open_field(), options);
  const Plan plan = session.plan(test4());
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  EXPECT_FALSE(crosses_fence(plan.raw));
  EXPECT_FALSE(crosses_fence(plan.smoothed));
  // Around the fence's east end at x = 34: at least 2 * sqrt(24^2 + 24^2) + 8 m.
  EXPECT_GT(plan.smoothed.length_m, 2 * std::hypot(24.0, 24.0) + 8.0 - 1e-9);
}

TEST(SessionOptions, InjectedCostObjectiveChangesThePlan) {
  SessionOptions options;
  options.cost_objective = [](const Scenario& s) {
    return std::make_unique<GeofencedCost>(s.vehicle.safety_distance);
  };
  const PlanningSession session(open_field(), options);
  const Plan plan = session.plan(test4());
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  EXPECT_FALSE(crosses_fence(plan.raw));
  EXPECT_FALSE(crosses_fence(plan.smoothed));
  EXPECT_LT(plan.smoothed.cost_m3, GeofencedCost::kCharge);

  const Plan straight = PlanningSession(open_field()).plan(test4());
  EXPECT_GT(plan.smoothed.cost_m3, straight.smoothed.cost_m3);
}

TEST(SessionOptions, ValidateAndCreate) {
  SessionOptions options;
  options.threads = 0;
  ASSERT_FALSE(options.validate());
  EXPECT_EQ(options.validate().error().message,
            "SessionOptions::threads: expected an integer >= 1, got 0");
  EXPECT_FALSE(PlanningSession::create(open_field(), options));

  Scenario bad = open_field();
  bad.guidance.process_std = -1.0;
  const auto refused = PlanningSession::create(bad);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "<test>: key 'guidance.process_std': expected a number in [0, 1000], got -1");

  const auto created = PlanningSession::create(open_field());
  ASSERT_TRUE(created) << created.error().message;
  EXPECT_EQ((*created)->plan(test4()).status, PlanStatus::kFound);
}

// The outcome says why as an enum (planner.h PlanReason); the message starts with the budget's
// words, so a caller never matches text.
TEST(PlanReason, EveryEndOfASearchHasItsReason) {
  const PlanningSession session(open_field());
  EXPECT_EQ(session.plan(test4()).reason, PlanReason::kReachedGoal);

  PlannerOptions budget = test4();
  budget.max_expansions = 3;
  const Plan stopped = session.plan(budget);
  EXPECT_EQ(stopped.status, PlanStatus::kBudgetExceeded);
  EXPECT_EQ(stopped.reason, PlanReason::kExpansionLimit);
  EXPECT_TRUE(is_budget(stopped.reason));
  EXPECT_EQ(budget_words(PlanReason::kExpansionLimit, budget), "expansion limit of 3 reached");
  EXPECT_EQ(stopped.message.rfind("expansion limit of 3 reached after 3 expansions; ", 0), 0u)
      << stopped.message;

  const std::atomic<bool> cancel{true};
  PlannerOptions cancelled = test4();
  cancelled.cancel = &cancel;
  EXPECT_EQ(session.plan(cancelled).reason, PlanReason::kInterrupted);

  PlannerOptions invalid = test4();
  invalid.suboptimality = 0.5;
  ASSERT_FALSE(invalid.validate());
  const Plan refused = session.plan(invalid);
  EXPECT_EQ(refused.status, PlanStatus::kNoPath);
  EXPECT_EQ(refused.reason, PlanReason::kInvalidOptions);
  EXPECT_EQ(refused.message, invalid.validate().error().message);
  EXPECT_EQ(refused.message, "suboptimality must be a finite factor of at least 1, got 0.5");
  PlannerOptions negative = test4();
  negative.time_limit_s = -1.0;
  EXPECT_EQ(session.plan(negative).reason, PlanReason::kInvalidOptions);

  Scenario no_wall_following = open_field();
  no_wall_following.modes.guidance = bit(GuidanceMode::kWallFollowing);
  PlannerOptions waypoint_only = test4();
  waypoint_only.modes.guidance = bit(GuidanceMode::kWaypoint);
  EXPECT_EQ(PlanningSession(no_wall_following).plan(waypoint_only).reason, PlanReason::kNoModes);

  Scenario walled_in = open_field();
  walled_in.boxes.push_back({Vec3(0, 40, -10), Vec3(60, 42, 20), Label::kBuilding});
  const Plan exhausted = PlanningSession(walled_in).plan(test4());
  EXPECT_EQ(exhausted.status, PlanStatus::kNoPath);
  EXPECT_EQ(exhausted.reason, PlanReason::kSearchExhausted);

  Scenario occupied_goal = open_field();
  occupied_goal.boxes.push_back({Vec3(8, 56, 2), Vec3(12, 58, 6), Label::kBuilding});
  EXPECT_EQ(PlanningSession(occupied_goal).plan(test4()).reason, PlanReason::kEndpointNotPosable);
}

}  // namespace
}  // namespace corridor
