// Issue 7, item 6: the same scenario and flags write byte-identical plan and simulation files
// across runs and thread counts (availability-map threads for plans, Monte Carlo threads for
// simulations), also when a budget cuts them short.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor {
namespace {

const std::string kGap = std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/gap.yaml";

Scenario gap() {
  Result<Scenario> s = load_scenario(kGap);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(*s);
}

PlannerOptions options_for(const char* modes, ExecutionModelKind model) {
  PlannerOptions options;
  options.modes = *parse_mode_set(modes);
  options.execution_model = model;
  return options;
}

TEST(PlanDeterminism, SameBytesForAnyAvailabilityThreadCount) {
  std::vector<std::string> joint, paper, partial;
  for (const int threads : {1, 2, 4}) {
    SessionOptions session_options;
    session_options.threads = threads;
    const PlanningSession session(gap(), session_options);
    joint.push_back(plan_to_json(session.plan(options_for("TEST4", ExecutionModelKind::kJoint))));
    if (threads == 2) continue;  // the paper model and a budget: 1 and 4 threads
    paper.push_back(plan_to_json(session.plan(options_for("TEST3", ExecutionModelKind::kPaper))));
    PlannerOptions limited = options_for("TEST4", ExecutionModelKind::kJoint);
    limited.max_expansions = 200;
    partial.push_back(plan_to_json(session.plan(limited)));
  }
  EXPECT_NE(joint[0].find("\"status\": \"found\""), std::string::npos);
  EXPECT_NE(paper[0].find("\"status\": \"found\""), std::string::npos);
  EXPECT_NE(partial[0].find("\"status\": \"budget_exceeded\""), std::string::npos);
  EXPECT_EQ(joint[1], joint[0]) << "2 threads";
  EXPECT_EQ(joint[2], joint[0]) << "4 threads";
  EXPECT_EQ(paper[1], paper[0]) << "4 threads";
  EXPECT_EQ(partial[1], partial[0]) << "4 threads";
}

TEST(SimulationDeterminism, SameBytesForAnyThreadCountFromAPlanFile) {
  SessionOptions session_options;
  session_options.threads = 2;
  const PlanningSession session(gap(), session_options);
  const std::string text =
      plan_to_json(session.plan(options_for("TEST1", ExecutionModelKind::kJoint)));
  const Result<Plan> plan = parse_plan(text, "gap.json");  // as `corridor simulate` reads it
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  ASSERT_EQ(plan->status, PlanStatus::kFound) << plan->message;
  std::vector<std::string> full, capped;
  for (const int threads : {1, 3}) {
    SimulatePlanOptions options;
    options.simulation.runs = 120;
    options.simulation.seed = 11;
    options.simulation.threads = threads;
    options.simulation.keep_partial = true;
    Result<SimulationReport> report = simulate_plan(session, *plan, options);
    ASSERT_TRUE(report.ok()) << report.error().message;
    full.push_back(simulation_report_to_json(*report));
    // A memory budget that holds half the runs: the same runs whatever the threads.
    ASSERT_TRUE(report->baseline.has_value()) << report->baseline_problem;
    const std::size_t nodes = report->plan.nodes.size() + report->baseline->nodes.size();
    options.simulation.sample_trajectories = 0;
    options.simulation.memory_limit_bytes =
        60 * (nodes * sizeof(NodeError) + 2 * sizeof(RunOutcome));
    Result<SimulationReport> cut = simulate_plan(session, *plan, options);
    ASSERT_TRUE(cut.ok()) << cut.error().message;
    EXPECT_EQ(cut->stop, SimulationStop::kMemoryLimit);
    EXPECT_EQ(cut->runs, 60u);
    capped.push_back(simulation_report_to_json(*cut));
  }
  EXPECT_EQ(full[0], full[1]);
  EXPECT_EQ(capped[0], capped[1]);
  EXPECT_NE(capped[0], full[0]);
}

}  // namespace
}  // namespace corridor
