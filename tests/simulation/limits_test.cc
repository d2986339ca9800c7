// Issue 7, item 2 for the Monte Carlo: a time limit, a memory budget and Ctrl-C (the cancel flag)
// stop a simulation cleanly with the runs completed, and those are always the first runs of the
// full simulation, draw for draw, whatever the thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/simulation_report.h"
#include "corridor/simulation/simulator.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

// A flat field with a long building on the +y side, the flight line at y = 30 (report_test.cc).
Scenario field_scenario() {
  Scenario s = testing::empty_scenario({61, 31, 8}, Vec3(2, 2, 3));
  s.name = "sim-limits";
  s.boxes.push_back({Vec3(0, 46, 0), Vec3(120, 60, 21), Label::kBuilding});
  s.start = Vec3(10, 30, 12);
  s.goal = Vec3(80, 30, 12);
  return s;
}

const PlanningSession& session() {
  static const PlanningSession s(field_scenario());
  return s;
}

const Plan& plan() {
  static const Plan p = [] {
    PlannerOptions options;
    options.modes = *parse_mode_set("TEST1");
    return session().plan(options);
  }();
  return p;
}

Flight straight_flight() {
  std::vector<PathStep> steps;
  for (int l = 0; l <= 6; ++l) {
    steps.push_back({NodeIndex{5 + 5 * l, 15, 4}, NavigationMode::kIns, GuidanceMode::kWaypoint});
  }
  Result<Flight> flight = flight_from_steps(session(), steps, "straight");
  EXPECT_TRUE(flight.ok()) << flight.error().message;
  return std::move(*flight);
}

// Run r of `part` is run r of `full`, bit for bit.
void expect_prefix(const MonteCarloResult& part, const MonteCarloResult& full) {
  ASSERT_LE(part.runs, full.runs);
  ASSERT_EQ(part.node_count, full.node_count);
  ASSERT_EQ(part.errors.size(), part.runs * part.node_count);
  ASSERT_EQ(part.outcomes.size(), part.runs);
  for (std::size_t r = 0; r < part.runs; ++r) {
    for (std::size_t n = 0; n < part.node_count; ++n) {
      const NodeError& a = part.error(r, n);
      const NodeError& b = full.error(r, n);
      ASSERT_EQ(std::memcmp(a.e.data(), b.e.data(), sizeof(double) * 6), 0) << "run " << r;
      ASSERT_EQ(std::memcmp(a.xtilde.data(), b.xtilde.data(), sizeof(double) * 6), 0);
    }
    EXPECT_EQ(part.outcomes[r].collided, full.outcomes[r].collided);
  }
  for (std::size_t r = 0; r < part.trajectories.size(); ++r) {
    EXPECT_EQ(part.trajectories[r], full.trajectories[r]) << "trajectory " << r;
  }
}

TEST(SimulationLimits, CancelledRunsArePrefixesOfTheFullSimulationForAnyThreadCount) {
  const Flight flight = straight_flight();
  SimulationOptions options;
  options.runs = 4000;
  options.seed = 9;
  options.threads = 1;
  const Result<MonteCarloResult> full = simulate_flight(session().context(), flight, options);
  ASSERT_TRUE(full.ok()) << full.error().message;
  EXPECT_EQ(full->stop, SimulationStop::kNone);
  EXPECT_EQ(full->requested_runs, 4000u);

  for (const int threads : {1, 3}) {
    std::atomic<bool> cancel{false};
    SimulationOptions partial = options;
    partial.threads = threads;
    partial.cancel = &cancel;
    partial.keep_partial = true;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      cancel.store(true);
    });
    const Result<MonteCarloResult> stopped = simulate_flight(session().context(), flight, partial);
    stopper.join();
    ASSERT_TRUE(stopped.ok()) << stopped.error().message;
    EXPECT_EQ(stopped->requested_runs, 4000u);
    if (stopped->runs < 4000) {
      EXPECT_EQ(stopped->stop, SimulationStop::kCancelled);
    }
    expect_prefix(*stopped, *full);
  }
}

TEST(SimulationLimits, TimeLimitStopsBetweenRunsWithAPrefix) {
  const Flight flight = straight_flight();
  SimulationOptions options;
  options.runs = 100'000;  // seconds: the limit must stop it
  options.seed = 4;
  options.threads = 2;
  options.sample_trajectories = 3;
  options.time_limit_s = 0.2;
  options.keep_partial = true;
  const auto started = std::chrono::steady_clock::now();
  const Result<MonteCarloResult> stopped = simulate_flight(session().context(), flight, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  EXPECT_EQ(stopped->stop, SimulationStop::kTimeLimit);
  EXPECT_GT(stopped->runs, 0u);
  EXPECT_LT(stopped->runs, options.runs);
  EXPECT_LT(seconds, 3.0);  // the 0.2 s plus one run per thread (and the records' allocation)

  SimulationOptions same = options;
  same.runs = stopped->runs;
  same.time_limit_s = 0.0;
  same.keep_partial = false;
  const Result<MonteCarloResult> full = simulate_flight(session().context(), flight, same);
  ASSERT_TRUE(full.ok());
  expect_prefix(*stopped, *full);
  EXPECT_EQ(full->runs, stopped->runs);

  // Without keep_partial a stop is an error, as before.
  SimulationOptions strict = options;
  strict.keep_partial = false;
  strict.runs = 100'000;
  strict.time_limit_s = 1e-9;
  const Result<MonteCarloResult> refused = simulate_flight(session().context(), flight, strict);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kBudgetExceeded);
}

TEST(SimulationLimits, MemoryLimitCapsTheRunsBeforeFlying) {
  const Flight flight = straight_flight();
  SimulationOptions options;
  options.runs = 500;
  options.seed = 2;
  options.sample_trajectories = 4;
  const SimulationRecordBytes bytes = simulation_record_bytes(flight, 4);
  EXPECT_EQ(bytes.per_run, flight.nodes.size() * sizeof(NodeError) + sizeof(RunOutcome));
  EXPECT_GT(bytes.fixed, 4 * flight.corridor.size() * sizeof(Vec3) - 1);
  options.memory_limit_bytes = bytes.fixed + 123 * bytes.per_run + bytes.per_run / 2;
  options.keep_partial = true;
  const Result<MonteCarloResult> capped = simulate_flight(session().context(), flight, options);
  ASSERT_TRUE(capped.ok());
  EXPECT_EQ(capped->runs, 123u);
  EXPECT_EQ(capped->stop, SimulationStop::kMemoryLimit);
  EXPECT_EQ(capped->errors.size(), 123 * capped->node_count);
  EXPECT_LE(capped->errors.capacity() * sizeof(NodeError) +
                capped->outcomes.capacity() * sizeof(RunOutcome),
            options.memory_limit_bytes);
  SimulationOptions unlimited = options;
  unlimited.memory_limit_bytes = 0;
  const Result<MonteCarloResult> full = simulate_flight(session().context(), flight, unlimited);
  ASSERT_TRUE(full.ok());
  expect_prefix(*capped, *full);

  options.keep_partial = false;
  EXPECT_EQ(simulate_flight(session().context(), flight, options).error().code,
            ErrorCode::kBudgetExceeded);
}

// The report of a partial simulation: its statistics are those of a full simulation of as many
// runs, and it says it is partial.
TEST(SimulationLimits, PartialReportEqualsTheFullReportOfItsRuns) {
  ASSERT_EQ(plan().status, PlanStatus::kFound) << plan().message;
  SimulatePlanOptions options;
  options.simulation.runs = 300;
  options.simulation.seed = 3;
  options.simulation.threads = 3;
  options.simulation.keep_partial = true;
  Result<SimulationReport> full_report = simulate_plan(session(), plan(), options);
  ASSERT_TRUE(full_report.ok()) << full_report.error().message;
  ASSERT_TRUE(full_report->baseline.has_value()) << full_report->baseline_problem;
  EXPECT_EQ(full_report->stop, SimulationStop::kNone);
  const nlohmann::json full_json = nlohmann::json::parse(simulation_report_to_json(*full_report));
  EXPECT_FALSE(full_json.contains("stopped"));
  EXPECT_FALSE(full_json.contains("requested_runs"));

  const std::size_t plan_nodes = full_report->plan.nodes.size();
  const std::size_t baseline_nodes = full_report->baseline->nodes.size();
  const std::uint64_t per_run =
      (plan_nodes + baseline_nodes) * sizeof(NodeError) + 2 * sizeof(RunOutcome);
  // Room for the records of 200 runs of both flights (no sampled trajectories).
  options.simulation.memory_limit_bytes = 200 * per_run + per_run / 2;
  options.simulation.sample_trajectories = 0;
  Result<SimulationReport> partial = simulate_plan(session(), plan(), options);
  ASSERT_TRUE(partial.ok()) << partial.error().message;
  EXPECT_EQ(partial->stop, SimulationStop::kMemoryLimit);
  EXPECT_EQ(partial->requested_runs, 300u);
  ASSERT_EQ(partial->runs, 200u);
  EXPECT_NE(partial->stop_message.find("memory limit"), std::string::npos);
  EXPECT_NE(partial->stop_message.find("after " + std::to_string(partial->runs) + " of 300 runs"),
            std::string::npos)
      << partial->stop_message;
  ASSERT_TRUE(partial->baseline.has_value()) << partial->baseline_problem;

  SimulatePlanOptions same = options;
  same.simulation.runs = partial->runs;
  same.simulation.memory_limit_bytes = 0;
  Result<SimulationReport> equal = simulate_plan(session(), plan(), same);
  ASSERT_TRUE(equal.ok());
  nlohmann::json a = nlohmann::json::parse(simulation_report_to_json(*partial));
  const nlohmann::json b = nlohmann::json::parse(simulation_report_to_json(*equal));
  EXPECT_EQ(a["requested_runs"], 300);
  EXPECT_EQ(a["stopped"], partial->stop_message);
  EXPECT_EQ(a["runs"], partial->runs);
  a.erase("requested_runs");
  a.erase("stopped");
  EXPECT_EQ(a, b);
  EXPECT_NE(simulation_report_to_markdown(*partial, "").find("**Partial result**"),
            std::string::npos);

  // Fewer than two runs fit: no statistics, an error naming the limit.
  options.simulation.memory_limit_bytes = per_run;
  const Result<SimulationReport> none = simulate_plan(session(), plan(), options);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kBudgetExceeded);
  EXPECT_NE(none.error().message.find("memory limit"), std::string::npos) << none.error().message;
}

TEST(SimulationLimits, InterruptedReportDropsTheBaselineOrCutsBothFlightsToTheSameRuns) {
  ASSERT_EQ(plan().status, PlanStatus::kFound) << plan().message;
  SimulatePlanOptions options;
  options.simulation.runs = 50'000;
  options.simulation.seed = 8;
  options.simulation.threads = 2;
  options.simulation.keep_partial = true;
  options.simulation.time_limit_s = 0.3;
  Result<SimulationReport> report = simulate_plan(session(), plan(), options);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_EQ(report->stop, SimulationStop::kTimeLimit);
  EXPECT_LT(report->runs, 50'000u);
  EXPECT_NE(report->stop_message.find("time limit of 0.300 s reached"), std::string::npos)
      << report->stop_message;
  // The plan's flight ran out of time: the baseline is not flown, and the report says why.
  EXPECT_FALSE(report->baseline.has_value());
  EXPECT_NE(report->baseline_problem.find("not flown"), std::string::npos);
}

}  // namespace
}  // namespace corridor
