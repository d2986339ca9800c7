// The bounded-suboptimal mode (PlannerOptions::suboptimality, weighted A*): on every scenario of
// the suite its path costs at most w times the exact search's, the plan states w, and w = 1 is
// the exact search itself.
#include <gtest/gtest.h>

#include <string>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor {
namespace {

std::string scenario_file(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

PlannerOptions search_only(const char* modes, double w) {
  PlannerOptions o;
  o.modes = *parse_mode_set(modes);
  o.smooth = false;
  o.suboptimality = w;
  return o;
}

class Suboptimality : public ::testing::TestWithParam<std::string> {};

TEST_P(Suboptimality, CostIsWithinTheStatedFactorOfTheExactSearch) {
  auto scenario = load_scenario(scenario_file(GetParam()));
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  for (const char* modes : {"TEST1", "TEST4"}) {
    const Plan exact = session.plan(search_only(modes, 1.0));
    ASSERT_EQ(exact.status, PlanStatus::kFound) << modes;
    EXPECT_EQ(exact.stats.suboptimality, 1.0);
    for (const double w : {1.25, 2.0}) {
      const Plan bounded = session.plan(search_only(modes, w));
      ASSERT_EQ(bounded.status, PlanStatus::kFound) << modes << " w " << w;
      EXPECT_EQ(bounded.stats.suboptimality, w);
      // The raw path's cost, re-evaluated from scratch: the search's own optimization target.
      EXPECT_LE(bounded.raw.cost_m3, w * exact.raw.cost_m3) << modes << " w " << w;
      EXPECT_GE(bounded.raw.cost_m3, exact.raw.cost_m3 * (1.0 - 1e-9)) << modes << " w " << w;
      RecordProperty(
          GetParam() + "_" + modes + "_w" + std::to_string(w) + "_expanded",
          std::to_string(bounded.stats.expanded) + " of " + std::to_string(exact.stats.expanded));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Suite, Suboptimality, ::testing::Values("wall", "gap", "canyon", "field"));

TEST(Suboptimality, ThePlanFileStatesTheBoundOnlyWhenAboveOne) {
  auto scenario = load_scenario(scenario_file("gap"));
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  const Plan exact = session.plan(search_only("TEST1", 1.0));
  EXPECT_EQ(plan_to_json(exact).find("suboptimality"), std::string::npos);
  const Plan bounded = session.plan(search_only("TEST1", 1.5));
  const std::string text = plan_to_json(bounded);
  EXPECT_NE(text.find("\"suboptimality\": 1.5"), std::string::npos);
  const auto read = parse_plan(text, "bounded.json");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->stats.suboptimality, 1.5);
}

TEST(Suboptimality, RefusesAFactorBelowOne) {
  auto scenario = load_scenario(scenario_file("gap"));
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  const Plan plan = session.plan(search_only("TEST1", 0.5));
  EXPECT_EQ(plan.status, PlanStatus::kNoPath);
  EXPECT_NE(plan.message.find("suboptimality"), std::string::npos) << plan.message;
}

}  // namespace
}  // namespace corridor
