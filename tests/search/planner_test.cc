#include "corridor/search/planner.h"

#include <gtest/gtest.h>

#include <limits>
#include <queue>

#include "corridor/io/plan_io.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

using testing::add_random_obstacles;
using testing::canyon_scenario;
using testing::empty_scenario;
using testing::remove_uncertainty;

ModeSet modes(const char* text) { return *parse_mode_set(text); }

PlannerOptions options_for(const char* mode_set,
                           ExecutionModelKind kind = ExecutionModelKind::kJoint) {
  PlannerOptions o;
  o.modes = modes(mode_set);
  o.execution_model = kind;
  return o;
}

// Textbook Dijkstra over lattice nodes with the exact safety test and the tube cost of S alone:
// the planner's answer when nothing is uncertain, computed without any of its machinery.
double dijkstra_cost(const PlanningSession& session, std::vector<double>* to_goal = nullptr,
                     bool from_goal = false) {
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  const ExactSafetyTest exact(map);
  const Mat3 S = safety_shape(session.scenario().vehicle.safety_distance);
  const TubeVolumeCost cost(session.scenario().vehicle.safety_distance);
  const NodeId start = g.id(*g.nearest(session.scenario().start));
  const NodeId goal = g.id(*g.nearest(session.scenario().goal));
  const NodeId source = from_goal ? goal : start;
  std::vector<double> dist(g.node_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    const NodeIndex a = g.index(n);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const NodeIndex b{a.i + di, a.j + dj, a.k + dk};
          if ((di | dj | dk) == 0 || !g.contains(b) || map.occupied(b)) continue;
          const Vec3 pa = g.position(a), pb = g.position(b);
          if (!exact.traversable(pa, S, pb, S)) continue;
          const double next = d + cost.edge_cost(pa, S, pb, S);
          if (next < dist[g.id(b)]) {
            dist[g.id(b)] = next;
            open.push({next, g.id(b)});
          }
        }
      }
    }
  }
  if (to_goal != nullptr) *to_goal = dist;
  return dist[from_goal ? start : goal];
}

Scenario random_small_scenario(unsigned seed) {
  Scenario s = empty_scenario({14, 14, 6}, Vec3(1, 1, 1));
  s.vehicle.safety_distance = Vec3(1.2, 1.2, 1.1);
  remove_uncertainty(s);
  add_random_obstacles(s, 0.12, seed);
  s.start = Vec3(1, 1, 3);
  s.goal = Vec3(12, 12, 3);
  // Keep start and goal usable whatever the obstacles.
  std::erase_if(s.boxes, [&](const BoxObstacle& b) {
    return (b.min - s.start).norm() < 2.5 || (b.min - s.goal).norm() < 2.5;
  });
  return s;
}

TEST(StrategyPlanner, MatchesDijkstraWhenNothingIsUncertain) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const PlanningSession session(random_small_scenario(seed));
    const double expected = dijkstra_cost(session);
    const SearchResult result =
        StrategyPlanner(session.context()).solve(options_for("nav=ins;guid=waypoint"));
    if (!std::isfinite(expected)) {
      EXPECT_EQ(result.status, PlanStatus::kNoPath) << "seed " << seed;
      continue;
    }
    ASSERT_EQ(result.status, PlanStatus::kFound) << "seed " << seed << ": " << result.message;
    const PathEvaluation raw =
        evaluate_path(session.context(), result.path, ExecutionModelKind::kJoint);
    ASSERT_TRUE(raw.valid) << raw.problem;
    EXPECT_NEAR(raw.path.cost_m3, expected, 1e-9 * expected) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 8);  // most random maps must have a path, or the test proves little
}

TEST(StrategyPlanner, HeuristicNeverExceedsTheCostToGo) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const PlanningSession session(random_small_scenario(seed));
    std::vector<double> to_goal;
    dijkstra_cost(session, &to_goal, /*from_goal=*/true);
    const LatticeGeometry& g = session.map().geometry();
    const Vec3 goal = g.position(*g.nearest(session.scenario().goal));
    const CostToGo table = CostToGo::compute(session.context(), g.id(*g.nearest(goal)));
    int tight = 0;
    for (NodeId n = 0; n < g.node_count(); ++n) {
      if (!std::isfinite(to_goal[n])) continue;
      EXPECT_LE(session.context().cost.heuristic(g.position(n), goal), to_goal[n] * (1 + 1e-12));
      EXPECT_LE(table.at(n), to_goal[n] * (1 + 1e-12)) << "node " << n;
      tight += table.at(n) >= to_goal[n] * (1 - 1e-12) ? 1 : 0;
    }
    // The table leaves out only the swept test, so on most nodes it is the exact cost-to-go.
    EXPECT_GT(tight, 0);
  }
}

// A plan is checked from its file alone with the exact safety test, not with the search's
// labels or its fast safety test.
void expect_plan_file_valid(const PlanningSession& session, const Plan& plan) {
  const auto reread = parse_plan(plan_to_json(plan), "<plan>");
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  const ExactSafetyTest exact(session.map());
  const PlanningContext context{session.scenario(), session.map(), session.availability(), exact,
                                session.context().cost};
  const ExecutionModelKind kind = plan.execution_model;
  for (const PlanPath* path : {&reread->raw, &reread->smoothed}) {
    const std::vector<PathStep> steps = steps_of(*path);
    const PathEvaluation again = evaluate_path(context, steps, kind);
    ASSERT_TRUE(again.valid) << again.problem;
    EXPECT_NEAR(again.path.cost_m3, path->cost_m3, 1e-9 * path->cost_m3);
    ASSERT_EQ(again.path.nodes.size(), path->nodes.size());
    for (std::size_t n = 0; n < steps.size(); ++n) {
      EXPECT_TRUE(again.path.nodes[n].E.isApprox(path->nodes[n].E, 1e-12)) << "node " << n;
      if (n == 0) continue;
      const NodeId id = session.map().geometry().id(steps[n].node);
      EXPECT_TRUE(session.availability().available(id, steps[n].navigation));
    }
  }
}

TEST(StrategyPlanner, CanyonTest1DetoursWhileTest3FollowsTheWall) {
  const PlanningSession session(canyon_scenario());
  const Plan test1 = session.plan(options_for("TEST1"));
  const Plan test3 = session.plan(options_for("TEST3"));
  ASSERT_EQ(test1.status, PlanStatus::kFound) << test1.message;
  ASSERT_EQ(test3.status, PlanStatus::kFound) << test3.message;
  expect_plan_file_valid(session, test1);
  expect_plan_file_valid(session, test3);

  // Inside the canyon (between the buildings, y in [20, 80]) at the flight level (z <= 15 m).
  const auto in_canyon_low = [](const PlanNode& n) {
    return std::abs(n.position.x()) < 12 && n.position.y() >= 20 && n.position.y() <= 80 &&
           n.position.z() <= 15;
  };
  for (const PlanNode& n : test1.raw.nodes) EXPECT_FALSE(in_canyon_low(n));
  bool followed_wall_low = false;
  for (const PlanNode& n : test3.raw.nodes) {
    followed_wall_low |= in_canyon_low(n) && n.guidance == GuidanceMode::kWallFollowing;
  }
  EXPECT_TRUE(followed_wall_low);
  EXPECT_LT(test3.smoothed.length_m, test1.smoothed.length_m);
  EXPECT_LT(test3.smoothed.cost_m3, test1.smoothed.cost_m3);
}

TEST(StrategyPlanner, SameInputSameBytes) {
  const PlanningSession session(canyon_scenario());
  // A second session too: nothing may depend on the state a session keeps between runs.
  const PlanningSession other(canyon_scenario());
  const std::string first = plan_to_json(session.plan(options_for("TEST4")));
  const std::string second = plan_to_json(session.plan(options_for("TEST4")));
  const std::string third = plan_to_json(other.plan(options_for("TEST4")));
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, third);
}

TEST(StrategyPlanner, ExpansionBudgetGivesAPartialPath) {
  const PlanningSession session(canyon_scenario());
  PlannerOptions o = options_for("TEST4");
  o.max_expansions = 50;
  const Plan plan = session.plan(o);
  EXPECT_EQ(plan.status, PlanStatus::kBudgetExceeded);
  EXPECT_NE(plan.message.find("expansion limit of 50"), std::string::npos) << plan.message;
  EXPECT_EQ(plan.stats.expanded, 50u);
  EXPECT_FALSE(plan.raw.empty());
}

TEST(StrategyPlanner, StartNotPosableSaysByHowMuch) {
  Scenario s = canyon_scenario();
  // 10 m from a wall of the canyon, while the initial augmented ellipsoid has a 12 m semi-axis.
  s.start = Vec3(-2, 30, 12);
  const PlanningSession session(std::move(s));
  const Plan plan = session.plan(options_for("TEST4"));
  EXPECT_EQ(plan.status, PlanStatus::kNoPath);
  EXPECT_NE(plan.message.find("start node"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("not posable"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("m of clearance missing"), std::string::npos) << plan.message;
}

TEST(StrategyPlanner, NoPathWhenTheSafetyDistanceBlocksEveryRoute) {
  Scenario s = empty_scenario({20, 20, 6}, Vec3(1, 1, 1));
  remove_uncertainty(s);
  s.vehicle.safety_distance = Vec3(1.5, 1.5, 1.2);
  s.start = Vec3(3, 10, 3);
  s.goal = Vec3(16, 10, 3);
  s.boxes.push_back({Vec3(9, -5, 0), Vec3(10, 30, 10), Label::kOther});  // a wall across
  const PlanningSession session(std::move(s));
  const Plan plan = session.plan(options_for("TEST1"));
  EXPECT_EQ(plan.status, PlanStatus::kNoPath);
  EXPECT_NE(plan.message.find("safety distance alone"), std::string::npos) << plan.message;
}

TEST(StrategyPlanner, NoPathWhenTheModesCannotCrossADeniedZone) {
  // The goal sits deep in a GPS-denied pocket too long for INS-only drift.
  Scenario s = canyon_scenario();
  s.goal = Vec3(0, 70, 12);
  s.boxes.push_back({Vec3(-60, 79, 0), Vec3(60, 90, 39), Label::kBuilding});  // close the end
  const PlanningSession session(std::move(s));
  const Plan plan = session.plan(options_for("TEST1"));
  EXPECT_EQ(plan.status, PlanStatus::kNoPath) << plan.message;
  EXPECT_NE(plan.message.find("unreachable with modes TEST1"), std::string::npos) << plan.message;
}

}  // namespace
}  // namespace corridor
