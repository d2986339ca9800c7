// The benchmark report: the paper's section VI as a Markdown page with tables and figures that a
// reader understands without the code, and the findings it must show, each checked on the data.
#pragma once

#include <string>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/report/benchmark.h"

namespace corridor {

// One claim of the experiment, checked on the benchmark's rows.
// Which claim of check_findings a finding checks: what the report branches on (the text of
// `claim` is for people).
enum class ClaimKind {
  kSearchNested,         // the search's raw path: TEST4 costs at most TEST1
  kSmoothedNested,       // the smoothed plan: TEST4 costs at most TEST1
  kCanyonNoGpsDenied,    // canyon: TEST1, TEST2 do not fly the GPS-denied stretch
  kCanyonWallFollowing,  // canyon: TEST3, TEST4 fly it with wall following, shorter
  kFieldLandmark,        // field: TEST4 uses landmark navigation
  kParetoNested,         // the Pareto search's raw paths: TEST4 <= TEST2, TEST3 <= TEST1
  kParetoNoCostlier,     // the Pareto search's raw path never costs more than the single-label's
};

struct Finding {
  ClaimKind kind = ClaimKind::kSearchNested;
  std::string scenario;
  std::string claim;  // what should hold, in words
  bool holds = false;
  std::string evidence;  // the numbers behind the verdict
};

// The suite's claims (issue: "what it must show"):
//  - on every scenario and execution model, TEST4's cost is at most TEST1's (nested mode sets);
//  - on `canyon`, TEST1 and TEST2 fly no GPS-denied stretch at the flight level, TEST3 and TEST4
//    fly one with wall following, on a shorter path;
//  - on `field`, TEST4 uses landmark navigation somewhere;
//  - where the runs were also planned with the Pareto search (BenchmarkOptions::compare_pareto):
//    its raw costs nest (TEST4 <= TEST2, TEST3 <= TEST1) and none is above the single-label
//    search's with the same modes (docs/model.md 8a).
std::vector<Finding> check_findings(const BenchmarkResult& result);

// Writes the figures of one scenario into `figures_dir`: one plan figure per execution model
// (a panel per mode set) and one availability figure at the start's layer.
Status write_scenario_figures(const PlanningSession& session, std::span<const BenchmarkRow> rows,
                              const std::string& figures_dir);

// The whole report; figure links are relative to the report's folder ("figures/...").
std::string benchmark_report(const BenchmarkResult& result);

// File names of the figures, shared by the writer and the report.
std::string plan_figure_name(const std::string& scenario, ExecutionModelKind model);
std::string availability_figure_name(const std::string& scenario);

}  // namespace corridor
