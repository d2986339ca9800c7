// Set-up stopped by Ctrl-C or a time limit (SessionOptions::stop, issue 12): every stage ends
// at its next poll with a conservative, consistent result, the session says which limit ended
// which stage, and its plan is a budget_exceeded plan without a path that the plan reader
// accepts. A condition that never fires changes nothing.
#include <gtest/gtest.h>

#include <string>

#include "corridor/availability/availability_maps.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/safety/safety.h"
#include "corridor/search/cost_to_go.h"
#include "support/session_options.h"

namespace corridor {
namespace {

using testing::session_options;

// 60 x 60 x 12 = 43,200 nodes: two buildings, landmarks, open sky.
Scenario test_scenario() {
  const std::string text = R"(name: stops
map:
  origin: [0, 0, 0]
  resolution: [2, 2, 2]
  size: [60, 60, 12]
terrain: {elevation: 0}
obstacles:
  - {box: {min: [30, 10, 0], max: [50, 60, 18]}, label: building}
  - {box: {min: [70, 50, 0], max: [90, 110, 14]}, label: building}
landmarks: [[20, 20, 0], [60, 40, 0], [100, 100, 0]]
start: [4, 4, 16]
goal: [110, 110, 16]
)";
  Result<Scenario> s = parse_scenario(text, "stops.yaml");
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(*s);
}

PlannerOptions test1() {
  PlannerOptions o;
  o.modes = *parse_mode_set("TEST1");
  return o;
}

TEST(SetupStop, CtrlCBeforeTheSetUpEndsEveryStageWithABudgetPlan) {
  std::atomic<bool> cancel{true};
  const StopCondition stop(&cancel, 0.0);
  const PlanningSession session(test_scenario(), session_options(1, &stop));
  ASSERT_FALSE(session.setup_status());
  EXPECT_EQ(session.setup_status().error().code, ErrorCode::kBudgetExceeded);
  // The first stage polled is the labelled map's first box.
  EXPECT_EQ(session.setup_status().error().message.rfind(
                "interrupted during the labelled map (box obstacles), ", 0),
            0u)
      << session.setup_status().error().message;
  const Plan plan = session.plan(test1());
  EXPECT_EQ(plan.status, PlanStatus::kBudgetExceeded);
  EXPECT_TRUE(plan.raw.nodes.empty());
  EXPECT_EQ(plan.stats.expanded, 0u);
  EXPECT_NE(plan.message.find("(set-up; no search was run)"), std::string::npos) << plan.message;
  EXPECT_EQ(plan.scenario, "stops");
  // The file it makes is one corridor's reader accepts, with the same status and message.
  const Result<Plan> reread = parse_plan(plan_to_json(plan), "stopped.json");
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  EXPECT_EQ(reread->status, PlanStatus::kBudgetExceeded);
  EXPECT_EQ(reread->message, plan.message);
}

TEST(SetupStop, EachStageStopsConservatively) {
  const Scenario s = test_scenario();
  const OccupancyMap map = build_occupancy_map(s);
  std::atomic<bool> cancel{true};
  const StopCondition stop(&cancel, 0.0);

  // Availability: no node has any mode, no landmark or wall is reported anywhere.
  const AvailabilityMaps full = AvailabilityMaps::compute(map, s.landmarks, s.availability, 2);
  const AvailabilityMaps cut =
      AvailabilityMaps::compute(map, s.landmarks, s.availability, 2, &stop);
  ASSERT_TRUE(stop.stopped());
  std::size_t full_modes = 0;
  for (NodeId id = 0; id < NodeId(map.geometry().node_count()); ++id) {
    EXPECT_EQ(cut.navigation_mask(id), 0) << id;
    EXPECT_TRUE(cut.visible_landmarks(id).empty()) << id;
    EXPECT_FALSE(cut.wall_in_range(id)) << id;
    full_modes += full.navigation_mask(id) != 0 ? 1 : 0;
  }
  EXPECT_GT(full_modes, map.geometry().node_count() / 2);  // the uncut maps have modes

  // Distance field: no clearance proved anywhere (0 everywhere it was not finished).
  const DistanceFieldSafetyTest cut_field(map, &stop);
  const DistanceFieldSafetyTest full_field(map);
  const NodeId open_node = map.geometry().id({2, 50, 6});
  EXPECT_GT(full_field.clearance(open_node), 10.0);
  EXPECT_EQ(cut_field.clearance(open_node), 0.0);

  // Cost-to-go: all zeros (admissible) once it has settled its first 4096 nodes.
  const AvailabilityMaps& availability = full;
  const TubeVolumeCost cost(s.vehicle.safety_distance);
  const PlanningContext context{s, map, availability, full_field, cost};
  const NodeId goal = map.geometry().id(*map.geometry().nearest(s.goal));
  const CostToGo exact = CostToGo::compute(context, goal);
  const CostToGo zeros = CostToGo::compute(context, goal, &stop);
  const NodeId start = map.geometry().id(*map.geometry().nearest(s.start));
  EXPECT_GT(exact.at(start), 0.0);
  EXPECT_EQ(zeros.at(start), 0.0);
}

TEST(SetupStop, AConditionThatNeverFiresChangesNoByte) {
  std::atomic<bool> cancel{false};
  const StopCondition stop(&cancel, 1e6, std::uint64_t(1) << 40);
  const PlanningSession with(test_scenario(), session_options(2, &stop));
  const PlanningSession without(test_scenario(), session_options(2));
  ASSERT_TRUE(with.setup_status());
  const Plan a = with.plan(test1());
  const Plan b = without.plan(test1());
  EXPECT_EQ(a.status, PlanStatus::kFound) << a.message;
  EXPECT_EQ(plan_to_json(a), plan_to_json(b));
  EXPECT_FALSE(stop.stopped());
}

}  // namespace
}  // namespace corridor
