#include "corridor/smoothing/smoother.h"

#include <gtest/gtest.h>

#include "corridor/pipeline/planning_session.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

PlannerOptions test_options(const char* modes) {
  PlannerOptions o;
  o.modes = *parse_mode_set(modes);
  return o;
}

// The smoothed path must pass every check from scratch with the exact safety test.
void expect_valid_with_exact_test(const PlanningSession& session, const PlanPath& path) {
  const ExactSafetyTest exact(session.map());
  const PlanningContext context{session.scenario(), session.map(), session.availability(), exact,
                                session.context().cost};
  const PathEvaluation again = evaluate_path(context, steps_of(path), ExecutionModelKind::kJoint);
  EXPECT_TRUE(again.valid) << again.problem;
}

TEST(Smoother, NeverRaisesACollisionOrAnUnavailableMode) {
  for (const char* modes : {"TEST1", "TEST3", "TEST4"}) {
    const PlanningSession session(testing::canyon_scenario());
    const Plan plan = session.plan(test_options(modes));
    ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
    expect_valid_with_exact_test(session, plan.smoothed);
    EXPECT_LE(plan.smoothed.nodes.size(), plan.raw.nodes.size());
    EXPECT_EQ(plan.smoothed.nodes.front().index, plan.raw.nodes.front().index);
    EXPECT_EQ(plan.smoothed.nodes.back().index, plan.raw.nodes.back().index);
  }
}

// In open flight the smoothed path is the straight line, with a few waypoints kept only where one
// long tube would overstate the corridor's volume (the initial uncertainty shrinks fast as GPS
// converges, faster than a single segment's linear taper can follow).
TEST(Smoother, StraightOpenFlightKeepsTheStraightLine) {
  Scenario s = testing::empty_scenario({30, 30, 8}, Vec3(2, 2, 3));
  s.start = Vec3(10, 10, 12);
  s.goal = Vec3(40, 40, 12);
  const PlanningSession session(std::move(s));
  const Plan plan = session.plan(test_options("TEST1"));
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  EXPECT_LE(plan.smoothed.nodes.size(), 5u);
  EXPECT_LT(plan.smoothed.nodes.size(), plan.raw.nodes.size() / 3);
  EXPECT_NEAR(plan.smoothed.length_m, std::sqrt(2.0) * 30.0, 1e-9);
  EXPECT_LE(plan.smoothed.cost_m3, plan.raw.cost_m3);
}

TEST(Smoother, NodesNearASegmentAreAtMostHalfAResolutionApart) {
  const LatticeGeometry g{Vec3::Zero(), Vec3(2, 2, 3), NodeIndex{20, 20, 5}};
  const std::vector<NodeIndex> near = nodes_near_segment(g, {0, 0, 1}, {10, 3, 1});
  ASSERT_FALSE(near.empty());
  EXPECT_EQ(near.back(), (NodeIndex{10, 3, 1}));
  for (std::size_t n = 1; n < near.size(); ++n) EXPECT_TRUE(are_neighbours(near[n - 1], near[n]));
}

}  // namespace
}  // namespace corridor
