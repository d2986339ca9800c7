// The paper's experiment (section VI) as a benchmark: every scenario of a suite planned with
// every mode set (TEST1..TEST4) and execution model, with plan files, a table and a report.
//
// Runs are independent; with `jobs` > 1 they run on several threads and give the same plans
// (each run's search is single-threaded and deterministic), though planning times then share
// the cores.
#pragma once

#include <array>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/progress.h"
#include "corridor/core/result.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/plan.h"
#include "corridor/search/planner.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor {

struct BenchmarkOptions {
  std::vector<std::string> scenarios;  // scenario files
  std::vector<ModeSet> mode_sets;
  std::vector<ExecutionModelKind> execution_models;
  PlannerOptions planner;              // budgets and smoothing; modes and model are set per run
  std::string output_dir;              // plan files go to <output_dir>/plans/; empty: none
  int jobs = 1;                        // runs planned at once
  bool record_time = false;            // planning times in the plan files (see PlanWriteOptions)
  // Monte Carlo flights of every found plan (and of the uncertainty-blind baseline) with this
  // many runs each; 0: none (issue: "is the plan really safe?").
  std::size_t simulate_runs = 0;
  std::uint64_t simulate_seed = 1;
  std::size_t max_nodes = 200'000'000;
  // Scenario files (each one of `scenarios`) whose runs are planned a second time with the
  // Pareto search (`SearchKind::kPareto`, the planner's cap and epsilon), for the report's side
  // by side of the two searches (issue 17). The single-label run is the row's plan; `planner`
  // must then ask for the single-label search.
  std::vector<std::string> compare_pareto;
  std::function<void(const std::string&)> progress;  // one line per finished run
  // Runs done of all runs and the expansions of every search so far (stage "bench"), at most
  // every 0.1 s and at the last run (core/progress.h); changes nothing.
  ProgressCallback on_progress;
};

class PlanningSession;
struct BenchmarkRow;
// Called once per scenario, after its runs, while its session still exists (figures).
using ScenarioDone =
    std::function<Status(const PlanningSession&, std::span<const BenchmarkRow>)>;

// Share of a path's length flown in each mode.
struct ModeShares {
  std::array<double, kNavigationModeCount> navigation{};
  std::array<double, kGuidanceModeCount> guidance{};
};
ModeShares mode_shares(const PlanPath& path);

// Where a path flies: metres at the start's altitude layer without GPS, and metres of wall
// following (sampled every half resolution along the smoothed path).
struct PathExposure {
  double gps_denied_at_flight_level_m = 0.0;
  double wall_following_m = 0.0;
};
PathExposure path_exposure(const PlanningSession& session, const PlanPath& path);

struct BenchmarkRow {
  std::string scenario;        // scenario name
  std::string scenario_file;
  std::string description;
  std::string modes;           // mode-set name
  ExecutionModelKind execution_model = ExecutionModelKind::kJoint;
  Plan plan;
  ModeShares shares;           // of the smoothed path
  PathExposure exposure;       // of the smoothed path
  std::string plan_file;       // where it was written, if it was
  std::optional<SimulationReport> simulation;  // with BenchmarkOptions::simulate_runs
  double setup_ms = 0.0;       // map and availability of the scenario
  // The same run with the Pareto search (BenchmarkOptions::compare_pareto) and its plan file
  // (<name>-pareto.json next to the row's own).
  std::optional<Plan> pareto;
  std::string pareto_plan_file;
};

struct BenchmarkResult {
  std::vector<BenchmarkRow> rows;  // scenario-major, then execution model, then mode set
};

// Plans every combination; fails only when a scenario cannot be read or a file written (or
// `on_scenario` fails).
Result<BenchmarkResult> run_benchmark(const BenchmarkOptions& options,
                                      const ScenarioDone& on_scenario = {});

// The table of docs/formats.md's benchmark columns, as Markdown.
std::string benchmark_table(const BenchmarkResult& result);

}  // namespace corridor
