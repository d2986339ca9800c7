// Timing of the strategy planner against the plain grid A* on the same map (issue 6): how long a
// plan takes, how much work and memory it needs, and how far it is from a distance-only search.
//
// For each scenario the session set-up (labelled map, availability maps, distance field,
// cost-to-go table) is timed on its own, then every mode set x execution model is planned
// `repeat` times, one run after another on the calling thread, and the medians and minima are
// kept. Planning is split as the pipeline runs it: the search (`StrategyPlanner::solve`), then the
// re-evaluation of its path and the smoothing. In the same run the plain A*
// (`baseline::GridAStar`, occupied nodes blocked, costs in metres) searches between the lattice
// nodes of the scenario's start and goal; it takes well under a millisecond, so each of its
// samples times a batch of searches and divides. The ratio of the two medians is issue 6's
// "within 10 times the plain A*" figure. The yardstick of issue 16 is a full 26-connected
// Dijkstra over the same lattice in the same run: the planner's cost-to-go table
// (`CostToGo::compute`, a backward Dijkstra from the goal over every node the safety ellipsoid
// S fits, tube-volume edge costs), timed with the set-up; `ratio_to_dijkstra` is the planner's
// median over its median.
//
// Everything but the times (and rates, and the machine section) is deterministic: the counts
// come from deterministic searches, and `repeatable` records that every repetition agreed.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/problem/scenario.h"
#include "corridor/search/plan.h"
#include "corridor/search/planner.h"

namespace corridor {

struct TimingOptions {
  std::vector<std::string> scenarios;  // scenario files (run_timing(options) only)
  std::vector<ModeSet> mode_sets;
  std::vector<ExecutionModelKind> execution_models;
  PlannerOptions planner;  // budgets, smoothing and cancel; modes and model are set per run
  int repeat = 5;          // plans per run (and samples of set-up and A*); at least 1
  // Each A* sample repeats the search until it has taken at least this long, so that a sample
  // of a 0.1 ms search is not dominated by the clock's resolution and call overhead.
  double astar_sample_ms = 20.0;
  std::size_t max_nodes = 200'000'000;               // refuse larger lattices
  std::function<void(const std::string&)> progress;  // one line per timed step
};

// Median and smallest of the samples of one quantity (ms), or median and largest of a rate.
struct TimeSummary {
  double median = 0.0;
  double min = 0.0;
};
struct RateSummary {
  double median = 0.0;  // the rate at the median time
  double max = 0.0;     // the rate at the smallest time
};
// Median (mean of the two middle ones for an even count) and minimum; {0, 0} when empty.
TimeSummary summarize(std::vector<double> samples);

struct MachineInfo {
  int nproc = 0;                           // online processors
  std::string cpu_model;                   // /proc/cpuinfo "model name", empty when unknown
  std::string compiler;                    // __VERSION__ of the compiler that built the library
  std::string build_type;                  // CMAKE_BUILD_TYPE of the library
  bool assertions = false;                 // built without NDEBUG
  std::vector<double> load_average_start;  // /proc/loadavg 1, 5, 15 min, when readable
  std::vector<double> load_average_end;
  std::string date_utc;  // when the run started, ISO 8601
};
MachineInfo machine_info();
// /proc/loadavg's three averages; empty when unreadable.
std::vector<double> load_average();

struct SetupTiming {
  TimeSummary map_ms;             // build_occupancy_map
  TimeSummary availability_ms;    // AvailabilityMaps::compute, one thread
  TimeSummary distance_field_ms;  // DistanceFieldSafetyTest
  TimeSummary cost_to_go_ms;      // CostToGo::compute for the goal: the full Dijkstra
  TimeSummary total_ms;           // the four in sequence
  double session_ms = 0.0;        // PlanningSession::setup_ms of the session the runs used
};

struct AStarTiming {
  std::string status;     // "found", "no_path", "invalid_endpoint", "budget_exceeded", "not_run"
  std::string message;    // why not run, when not run
  NodeIndex start, goal;  // lattice nodes nearest to the scenario's start and goal
  double cost_m = 0.0;    // path length (metres), when found
  std::size_t path_nodes = 0;   // nodes of the path, start and goal included
  std::uint64_t expanded = 0;   // per search
  std::uint64_t generated = 0;  // per search
  double build_ms = 0.0;        // voxel grid and planner set-up, once
  std::uint64_t batch = 0;      // searches per sample
  TimeSummary time_ms;          // per search
  RateSummary expansions_per_s;
};

// The full 26-connected Dijkstra over the lattice (CostToGo::compute from the goal): the
// yardstick of issue 16.
struct DijkstraTiming {
  std::size_t nodes_settled = 0;  // nodes with a finite cost-to-go (reachable with S alone)
  TimeSummary time_ms;            // per full search (= setup.cost_to_go_ms)
};

struct ScenarioTiming {
  std::string scenario;  // name
  std::string file;      // scenario file (Scenario::source)
  std::size_t nodes = 0;
  std::size_t occupied = 0;
  SetupTiming setup;
  AStarTiming astar;
  DijkstraTiming dijkstra;
};

struct TimingRow {
  std::string scenario;
  std::string modes;
  ExecutionModelKind execution_model = ExecutionModelKind::kJoint;
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;
  double cost_m3 = 0.0;  // smoothed plan, when found
  // Of the first repetition; `repeatable` is false when a later one disagreed.
  std::uint64_t expanded = 0;
  std::uint64_t generated = 0;
  std::uint64_t edges_evaluated = 0;
  std::uint64_t peak_bytes = 0;
  bool repeatable = true;
  int samples = 0;               // repetitions that ran (fewer than `repeat` when interrupted)
  TimeSummary search_ms;         // wall clock around StrategyPlanner::solve
  TimeSummary search_loop_ms;    // the search's own stats.time_ms (its A* loop, no set-up)
  TimeSummary postprocess_ms;    // re-evaluation of the path and smoothing
  TimeSummary total_ms;          // search + postprocess: PlanningSession::plan's work
  RateSummary expansions_per_s;  // over search_ms
  RateSummary edges_per_s;       // edges propagated per second of search_ms
  // peak_bytes / generated: memory per generated state, fixed tables included (generated counts
  // improvements of a state too, so this is a lower bound of the bytes per reached state for
  // large searches); 0 when nothing was generated.
  double peak_bytes_per_generated = 0.0;
  double ratio_total = 0.0;   // total_ms.median / astar.time_ms.median; 0 without an A* time
  double ratio_search = 0.0;  // search_ms.median / astar.time_ms.median
  // The same over the full Dijkstra's median (dijkstra.time_ms); 0 without a Dijkstra time.
  double ratio_dijkstra_total = 0.0;
  double ratio_dijkstra_search = 0.0;
};

struct TimingResult {
  MachineInfo machine;
  int repeat = 0;
  PlannerOptions planner;  // budgets as run (cancel not kept)
  double astar_sample_ms = 0.0;
  std::vector<ScenarioTiming> scenarios;
  std::vector<TimingRow> rows;        // scenario-major, then execution model, then mode set
  bool interrupted = false;           // planner.cancel was set: the result is partial
  double process_peak_rss_mib = 0.0;  // getrusage, after the run
};

// Loads every file of options.scenarios and times it; fails when a file cannot be read or
// options are invalid (repeat < 1, no mode set or model).
Result<TimingResult> run_timing(const TimingOptions& options);
// The same for scenarios in memory (ScenarioTiming::file is each one's `source`).
Result<TimingResult> run_timing(std::span<const Scenario> scenarios, const TimingOptions& options);

// "corridor-timing/1" JSON, keys in a fixed order, two-space indent, final newline.
std::string timing_json(const TimingResult& result);
// Markdown: the machine, the per-scenario table (set-up, A*) and the per-run table.
std::string timing_table(const TimingResult& result);

}  // namespace corridor
