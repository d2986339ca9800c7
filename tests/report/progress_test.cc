// The library's progress hooks (core/progress.h) in the search, the Monte Carlo and the
// benchmark: called, with counts that only grow and end at the total, and without changing a
// single byte of what they report on.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/report/benchmark.h"
#include "corridor/simulation/simulation_report.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

std::string scenario_path(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

TEST(ProgressHooks, SearchReportsEvery4096ExpansionsAndChangesNothing) {
  const PlanningSession session(load_scenario(scenario_path("canyon")).value());
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST4");
  const Plan quiet = session.plan(options);
  std::vector<Progress> seen;
  options.progress = [&](const Progress& p) { seen.push_back(p); };
  const Plan watched = session.plan(options);
  EXPECT_EQ(plan_to_json(watched), plan_to_json(quiet));
  ASSERT_EQ(watched.status, PlanStatus::kFound);
  ASSERT_GE(watched.stats.expanded, 4096u) << "the test needs a search of 4096 expansions";
  EXPECT_EQ(seen.size(), watched.stats.expanded / 4096);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].stage, "search");
    EXPECT_EQ(seen[i].expansions, 4096u * (i + 1));
    EXPECT_EQ(seen[i].total, 0u);
    if (i > 0) {
      EXPECT_GE(seen[i].elapsed_s, seen[i - 1].elapsed_s);
    }
  }
}

TEST(ProgressHooks, MonteCarloCountsRunsToTheEnd) {
  const PlanningSession session(load_scenario(scenario_path("wall")).value());
  PlannerOptions planner;
  planner.modes = *parse_mode_set("TEST4");
  const Plan plan = session.plan(planner);
  ASSERT_EQ(plan.status, PlanStatus::kFound);
  SimulatePlanOptions options;
  options.simulation.runs = 60;
  options.simulation.threads = 2;
  options.baseline = false;
  const Result<SimulationReport> quiet = simulate_plan(session, plan, options);
  ASSERT_TRUE(quiet);
  std::vector<Progress> seen;
  options.simulation.progress = [&](const Progress& p) { seen.push_back(p); };
  const Result<SimulationReport> watched = simulate_plan(session, plan, options);
  ASSERT_TRUE(watched);
  EXPECT_EQ(simulation_report_to_json(*watched), simulation_report_to_json(*quiet));
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].done, seen[i - 1].done);
  EXPECT_EQ(seen.back().done, 60u);
  EXPECT_EQ(seen.back().total, 60u);
  EXPECT_EQ(seen.back().stage, "plan");
}

TEST(ProgressHooks, BenchmarkCountsRunsAndExpansions) {
  BenchmarkOptions options;
  options.scenarios = {scenario_path("wall")};
  options.mode_sets = {*parse_mode_set("TEST1"), *parse_mode_set("TEST3")};
  options.execution_models = {ExecutionModelKind::kJoint};
  options.jobs = 2;
  std::vector<Progress> seen;
  options.on_progress = [&](const Progress& p) { seen.push_back(p); };
  const Result<BenchmarkResult> result = run_benchmark(options);
  ASSERT_TRUE(result);
  ASSERT_FALSE(seen.empty());
  std::uint64_t expanded = 0;
  for (const BenchmarkRow& row : result->rows) expanded += row.plan.stats.expanded;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].done, seen[i - 1].done);
    EXPECT_GE(seen[i].expansions, seen[i - 1].expansions);
  }
  EXPECT_EQ(seen.back().stage, "bench");
  EXPECT_EQ(seen.back().done, 2u);
  EXPECT_EQ(seen.back().total, 2u);
  EXPECT_EQ(seen.back().expansions, expanded);
}

}  // namespace
}  // namespace corridor
