// The consistency and collision report of a Monte Carlo simulation (corridor-sim/1), its
// Markdown rendering and its figure.
//
// Per node of a flight, against both execution models:
//  - the sample mean and covariance (divisor R - 1) of the flown error e and of the estimation
//    error x~ over the R runs;
//  - the mean NEES e^T E^-1 e (6-D) and e_X^T E_X^-1 e_X (3-D position), whose expectations are 6
//    and 3 with the chi-square bounds of statistics.h;
//  - the share of runs inside the 2-sigma ellipsoid of the position (e_X^T E_X^-1 e_X <= 4, the
//    ellipsoid docs/model.md section 6 inflates), expectation P(chi2_3 <= 4) = 0.7385, with its Wilson
//    interval;
//  - the same for x~ against P (the localization filter's own consistency).
// Per flight: the share of runs whose safety ellipsoid touched an occupied node, with its Wilson
// interval. The baseline (baseline.h) is a second flight of the same report.
//
// The JSON is deterministic: the same simulation gives the same bytes (no timing, no thread
// count).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/plan.h"
#include "corridor/simulation/flight.h"
#include "corridor/simulation/simulator.h"
#include "corridor/simulation/statistics.h"

namespace corridor {

inline constexpr const char* kSimulationReportFormat = "corridor-sim/1";

// One error against one predicted covariance at one node.
struct ErrorConsistency {
  bool defined = false;             // the prediction is positive definite
  double nees_mean = 0.0;           // 6-D
  double nees_position_mean = 0.0;  // 3-D, position block
  double inside_2sigma = 0.0;       // share of runs
  Interval inside_2sigma_ci;        // Wilson, at the report's confidence
  // sqrt(tr(sample position covariance) / tr(predicted)): > 1 when the model is optimistic.
  double position_sigma_ratio = 0.0;
};

struct NodeConsistency {
  NodePrediction prediction;
  std::size_t first_contacts = 0;  // runs whose first contact was on the leg into this node
                                   // (at the start node: at the start itself)
  Vec6 mean_e = Vec6::Zero();
  Mat6 sample_cov_e = Mat6::Zero();
  Vec6 mean_xtilde = Vec6::Zero();
  Mat6 sample_cov_xtilde = Mat6::Zero();
  ErrorConsistency paper;         // e against E_paper
  ErrorConsistency joint;         // e against E_joint
  ErrorConsistency localization;  // x~ against P
};

struct FlightReport {
  std::string name;
  double length_m = 0.0;
  double duration_s = 0.0;
  double ins_only_s = 0.0;
  std::size_t collisions = 0;
  double collision_rate = 0.0;
  Interval collision_ci;
  std::vector<NodeConsistency> nodes;
  // For the figure (not written to the JSON):
  std::vector<std::vector<Vec3>> trajectories;
  std::vector<bool> trajectory_collided;
  std::vector<std::size_t> trajectory_collision_sample;  // index of the first contact's point
  std::vector<CorridorSample> corridor;
  std::vector<FlightLeg> legs;
};

// The statistics of one flight's Monte Carlo. runs >= 2.
FlightReport summarize_flight(const Flight& flight, const MonteCarloResult& result,
                              double confidence = 0.95);

struct ConsistencyExpectations {
  double confidence = 0.95;
  Interval nees_mean;           // 6-D
  Interval nees_position_mean;  // 3-D
  double inside_2sigma = 0.0;   // P(chi2_3 <= 4)
  // Where the share of R consistent runs falls with `confidence`: Wilson interval of the
  // expectation's count, for reading the table.
  Interval inside_2sigma_range;
};
ConsistencyExpectations consistency_expectations(std::size_t runs, double confidence = 0.95);

struct SimulationReport {
  std::string scenario;
  std::string plan_modes;            // the plan's mode set
  std::string plan_execution_model;  // the model the plan was made with
  std::size_t runs = 0;              // runs flown (of both flights)
  std::uint64_t seed = 0;
  // A partial result (SimulationOptions::keep_partial): the runs asked for, why fewer flew, and
  // that said for a person ("time limit of 2 s reached after 120 of 1000 runs").
  std::size_t requested_runs = 0;
  SimulationStop stop = SimulationStop::kNone;
  std::string stop_message;
  bool corner_feedforward = true;
  bool exact_truth = false;
  FilterLinearization filter_linearization = FilterLinearization::kNominal;
  ConsistencyExpectations expectations;
  // Sampled true trajectories written to the JSON per flight (at most the sampled ones; 0: none),
  // positions to the millimetre: what `corridor view --simulation` draws.
  std::size_t json_trajectories = 0;
  FlightReport plan;
  std::optional<FlightReport> baseline;
  std::string baseline_problem;  // why there is no baseline, when there is none
};

struct SimulatePlanOptions {
  SimulationOptions simulation;
  bool baseline = true;  // also plan and fly the uncertainty-blind shortest path
  // Trajectories written to the JSON: SimulationReport::json_trajectories.
  std::size_t json_trajectories = 0;
  double confidence = 0.95;

  // SimulationOptions::validate, and at least 2 runs (a covariance), a confidence in (0, 1).
  Status validate() const;
};

// Flies the plan's smoothed path (its raw path when it has no smoothed one) and, if asked, the
// baseline; both with the same seed. The plan must be found and belong to the session's scenario
// (same name, passes re-evaluation).
// Limits (options.simulation): memory_limit_bytes bounds the run records of both flights together
// (the runs are capped before flying), time_limit_s the whole call. With keep_partial a stop
// gives the report of the runs completed (at least 2; both flights over the same first runs, the
// baseline dropped when the plan's flight already stopped); the JSON then has `requested_runs`
// and `stopped` and the Markdown says so. Without it, or with fewer than 2 runs, a stop is a
// kBudgetExceeded error.
Result<SimulationReport> simulate_plan(const PlanningSession& session, const Plan& plan,
                                       const SimulatePlanOptions& options);

// corridor-sim/1 JSON (two-space indentation, a final newline).
std::string simulation_report_to_json(const SimulationReport& report);
// The Markdown report; `figure_file` (relative to the Markdown file) is linked when not empty.
std::string simulation_report_to_markdown(const SimulationReport& report,
                                          const std::string& figure_file);
// One Markdown table row group for the benchmark report: the plan and baseline collision rates
// of each report, one row per scenario (header included).
std::string collision_comparison_table(std::span<const SimulationReport> reports);

// The files of a report written to `output`: STEM.json, STEM.md and STEM.png, a trailing ".json"
// of `output` dropped first. write_simulation_report (simulation_figure.h) writes all three.
struct ReportFiles {
  std::string json;
  std::string markdown;
  std::string figure;
};
ReportFiles report_files(const std::string& output);

// Writes `text` to `path` (kIo naming the file when it cannot).
Status write_text_file(const std::string& path, const std::string& text);

}  // namespace corridor
