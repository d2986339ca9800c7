// Opt-in (not registered with ctest): `simulation_long_test`. Larger Monte Carlo runs behind the
// numbers of docs/simulation.md: the paper model's optimism in INS-only flight (with its figure)
// and the consistency and collision report of every benchmark scenario and mode set.
// Outputs go to CORRIDOR_BINARY_DIR/simulation_long/.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/report/simulation_figure.h"
#include "corridor/simulation/simulation_report.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

std::filesystem::path output_dir() {
  const std::filesystem::path dir = std::filesystem::path(CORRIDOR_BINARY_DIR) / "simulation_long";
  std::filesystem::create_directories(dir);
  return dir;
}

// Straight INS-only waypoint flight from the benchmark's initial uncertainty, a node every 4 m
// (1.14 s) for 20 s: the curve of docs/model.md section 5's claim (paper ~6 m, truth ~16 m per axis
// after 10 s).
TEST(SimulationLong, PaperModelOptimismInInsOnlyFlight) {
  Scenario s = testing::empty_scenario({61, 31, 8}, Vec3(2, 2, 3));
  s.name = "ins-only";
  s.start = Vec3(10, 30, 12);
  s.goal = Vec3(90, 30, 12);
  const PlanningSession session(s);
  std::vector<PathStep> steps;
  for (int i = 5; i <= 45; i += 2) {
    steps.push_back({NodeIndex{i, 15, 4}, NavigationMode::kIns, GuidanceMode::kWaypoint});
  }
  Result<Flight> flight = flight_from_steps(session, steps, "INS-only straight flight");
  ASSERT_TRUE(flight.ok());
  SimulationOptions options;
  options.runs = 5000;
  options.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  Result<MonteCarloResult> mc = simulate_flight(session.context(), *flight, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(mc.ok());
  const FlightReport report = summarize_flight(*flight, *mc);
  std::printf("%zu runs of %.1f s INS-only flight in %.2f s\n", options.runs, flight->duration_s(),
              seconds);
  std::printf(
      "  t (s)  MC per-axis sigma (m)   joint    paper   NEES joint  NEES paper  "
      "in-2sigma paper\n");
  const Interval bounds = mean_nees_bounds(6, options.runs, 0.999);
  for (const NodeConsistency& n : report.nodes) {
    const auto axis = [](const Mat6& m) {
      return std::sqrt(m.topLeftCorner<3, 3>().trace() / 3.0);
    };
    std::printf("  %5.1f  %6.2f %6.2f %6.2f  %6.2f  %6.2f   %8.2f   %8.2f   %6.3f\n",
                n.prediction.t_s, std::sqrt(n.sample_cov_e(0, 0)), std::sqrt(n.sample_cov_e(1, 1)),
                std::sqrt(n.sample_cov_e(2, 2)), axis(n.prediction.E_joint),
                axis(n.prediction.E_paper), n.joint.nees_mean, n.paper.nees_mean,
                n.paper.inside_2sigma);
    EXPECT_TRUE(bounds.contains(n.joint.nees_mean)) << n.prediction.t_s;
  }
  const std::string png = (output_dir() / "ins_only_optimism.png").string();
  ASSERT_TRUE(render_sigma_figure(report,
                                  "INS-only waypoint flight from 2 m, 0.4 m/s: the paper model's "
                                  "E is optimistic",
                                  options.runs, png)
                  .ok());
  std::printf("wrote %s\n", png.c_str());
}

// Every scenario of scenarios/ with every mode set: plan, fly 2000 runs, write the reports and
// the collision comparison table of the benchmark report.
TEST(SimulationLong, BenchmarkScenarios) {
  std::vector<SimulationReport> reports;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(CORRIDOR_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    Result<Scenario> scenario = load_scenario(file.string());
    ASSERT_TRUE(scenario.ok()) << scenario.error().message;
    SessionOptions session_options;
    session_options.threads = 2;
    const PlanningSession session(std::move(*scenario), session_options);
    for (const char* modes : {"TEST1", "TEST2", "TEST3", "TEST4"}) {
      PlannerOptions planner;
      planner.modes = *parse_mode_set(modes);
      const Plan plan = session.plan(planner);
      if (plan.status != PlanStatus::kFound) {
        std::printf("%s %s: %s\n", session.scenario().name.c_str(), modes, plan.message.c_str());
        continue;
      }
      SimulatePlanOptions options;
      options.simulation.runs = 2000;
      options.simulation.threads = 2;
      const auto t0 = std::chrono::steady_clock::now();
      Result<SimulationReport> report = simulate_plan(session, plan, options);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ASSERT_TRUE(report.ok()) << report.error().message;
      const std::string stem = (output_dir() / (session.scenario().name + "_" + modes)).string();
      ASSERT_TRUE(write_simulation_report(session, *report, stem).ok());
      int outside = 0;
      const ConsistencyExpectations& x = report->expectations;
      for (const NodeConsistency& n : report->plan.nodes) {
        outside += n.joint.defined && !x.nees_mean.contains(n.joint.nees_mean) ? 1 : 0;
      }
      std::printf(
          "%-9s %s: plan %5.1f s, collisions %.2f %%, joint NEES outside the 95 %% range "
          "at %d of %zu nodes; baseline collisions %.2f %%; %.2f s\n",
          session.scenario().name.c_str(), modes, report->plan.duration_s,
          100.0 * report->plan.collision_rate, outside, report->plan.nodes.size(),
          report->baseline ? 100.0 * report->baseline->collision_rate : -1.0, seconds);
      if (report->baseline) {
        EXPECT_LE(report->plan.collision_ci.low, report->baseline->collision_ci.high)
            << session.scenario().name << " " << modes;
      }
      reports.push_back(std::move(*report));
    }
  }
  const std::string table = collision_comparison_table(reports);
  std::ofstream(output_dir() / "collision_comparison.md") << table;
  std::printf("\n%s", table.c_str());
}

}  // namespace
}  // namespace corridor
