#include "corridor/report/timing.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "corridor/availability/availability_maps.h"
#include "corridor/baseline/grid_astar.h"
#include "corridor/baseline/voxel_grid.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/safety/cost.h"
#include "corridor/safety/safety.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"
#include "corridor/smoothing/smoother.h"
#include "corridor/core/text.h"
#include "corridor/io/scenario.h"

#ifndef CORRIDOR_BUILD_TYPE
#define CORRIDOR_BUILD_TYPE ""
#endif

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool cancelled(const PlannerOptions& options) {
  return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
}

std::string fixed(double value, int decimals) { return fixed_decimals(value, decimals); }

// 1234567 -> "1.23 M": rates span six orders of magnitude between the A* and the planner.
std::string si(double value) {
  if (value >= 1e9) return fixed(value / 1e9, 2) + " G";
  if (value >= 1e6) return fixed(value / 1e6, 2) + " M";
  if (value >= 1e3) return fixed(value / 1e3, 1) + " k";
  return fixed(value, 0);
}

// Times of a few hundred microseconds need four decimals of a millisecond; more digits are the
// clock's noise and only make the file harder to read.
// Dividing by a power of ten (not multiplying by its inverse) gives the double nearest to the
// decimal, which the JSON writer then prints in its short form.
double round_to(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

std::string index_text(const NodeIndex& n) {
  return "(" + std::to_string(n.i) + ", " + std::to_string(n.j) + ", " + std::to_string(n.k) + ")";
}

RateSummary rate_of(double count, const TimeSummary& ms) {
  RateSummary rate;
  if (ms.median > 0.0) rate.median = count / (ms.median * 1e-3);
  if (ms.min > 0.0) rate.max = count / (ms.min * 1e-3);
  return rate;
}

std::string astar_status(baseline::GridSearchStatus status) {
  switch (status) {
    case baseline::GridSearchStatus::kFound:
      return "found";
    case baseline::GridSearchStatus::kNoPath:
      return "no_path";
    case baseline::GridSearchStatus::kInvalidEndpoint:
      return "invalid_endpoint";
    case baseline::GridSearchStatus::kBudgetExceeded:
      return "budget_exceeded";
  }
  return "no_path";
}

std::string read_cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string model = line.substr(colon + 1);
    const auto first = model.find_first_not_of(" \t");
    return first == std::string::npos ? std::string() : model.substr(first);
  }
  return {};
}

std::string compiler_version() {
#if defined(__clang__)
  return __VERSION__;  // already names the compiler ("Debian Clang 14.0.6")
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return __VERSION__;
#endif
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (gmtime_r(&now, &tm) == nullptr) return {};
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

double peak_rss_mib() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return double(usage.ru_maxrss) / 1024.0;  // KiB on Linux
}

// The A* searches have effects (the planner's reused state), but their cost is stored anyway so
// that no compiler can drop a search whose only visible result is unused.
volatile double astar_sink = 0.0;
void benchmark_guard(double value) { astar_sink = value; }

void report(const TimingOptions& options, const std::string& line) {
  if (options.progress) options.progress(line);
}

// The session's set-up, component by component, as PlanningSession builds it (one thread).
// `settled` receives the number of nodes the cost-to-go's full Dijkstra reached.
SetupTiming time_setup(const Scenario& scenario, const TimingOptions& options,
                       std::size_t& settled) {
  std::vector<double> map_ms, availability_ms, field_ms, ctg_ms, total_ms;
  for (int r = 0; r < options.repeat && !cancelled(options.planner); ++r) {
    auto t0 = Clock::now();
    const OccupancyMap map = build_occupancy_map(scenario);
    map_ms.push_back(ms_since(t0));
    t0 = Clock::now();
    const AvailabilityMaps availability =
        AvailabilityMaps::compute(map, scenario.landmarks, scenario.availability, 1);
    availability_ms.push_back(ms_since(t0));
    t0 = Clock::now();
    const DistanceFieldSafetyTest safety(map);
    field_ms.push_back(ms_since(t0));
    const TubeVolumeCost cost(scenario.vehicle.safety_distance);
    const PlanningContext context{scenario, map, availability, safety, cost};
    t0 = Clock::now();
    if (const auto goal = map.geometry().nearest(scenario.goal)) {
      const CostToGo table = CostToGo::compute(context, map.geometry().id(*goal));
      ctg_ms.push_back(ms_since(t0));
      if (r == 0) {
        settled = 0;
        for (std::size_t n = 0; n < map.geometry().node_count(); ++n) {
          settled += std::isfinite(table.at(NodeId(n))) ? 1 : 0;
        }
      }
    } else {
      ctg_ms.push_back(0.0);
    }
    total_ms.push_back(map_ms.back() + availability_ms.back() + field_ms.back() + ctg_ms.back());
    report(options, scenario.name + ": set-up " + std::to_string(r + 1) + "/" +
                        std::to_string(options.repeat) + ": " + fixed(total_ms.back(), 1) +
                        " ms (availability " + fixed(availability_ms.back(), 1) +
                        " ms, cost-to-go " + fixed(ctg_ms.back(), 1) + " ms)");
  }
  SetupTiming setup;
  setup.map_ms = summarize(map_ms);
  setup.availability_ms = summarize(availability_ms);
  setup.distance_field_ms = summarize(field_ms);
  setup.cost_to_go_ms = summarize(ctg_ms);
  setup.total_ms = summarize(total_ms);
  return setup;
}

// The plain A* between the lattice nodes of start and goal, occupied nodes blocked.
AStarTiming time_astar(const PlanningSession& session, const TimingOptions& options) {
  AStarTiming timing;
  const Scenario& scenario = session.scenario();
  const LatticeGeometry& geometry = session.map().geometry();
  const auto start = geometry.nearest(scenario.start);
  const auto goal = geometry.nearest(scenario.goal);
  if (!start || !goal) {
    timing.status = "not_run";
    timing.message = "start or goal outside the lattice";
    return timing;
  }
  timing.start = *start;
  timing.goal = *goal;
  auto t0 = Clock::now();
  auto grid = baseline::voxel_grid_from(session.map());
  if (!grid) {
    timing.status = "not_run";
    timing.message = grid.error().message;
    return timing;
  }
  baseline::GridAStar astar(std::move(grid).value(), baseline::lattice_move_costs(geometry));
  timing.build_ms = ms_since(t0);

  // Once with the path, for its cost and size; the timed searches do not record it.
  const baseline::GridSearchResult first = astar.search(*start, *goal, {true, 0});
  timing.status = astar_status(first.status);
  timing.cost_m = first.status == baseline::GridSearchStatus::kFound ? first.cost : 0.0;
  timing.path_nodes = first.path.size();
  timing.expanded = first.expanded;
  timing.generated = first.generated;

  // Calibrate the batch on a few searches, then time `repeat` batches.
  const baseline::GridSearchOptions quiet{false, 0};
  t0 = Clock::now();
  int calibration = 0;
  do {
    benchmark_guard(astar.search(*start, *goal, quiet).cost);
    ++calibration;
  } while (ms_since(t0) < 1.0 && calibration < 1000);
  const double each_ms = std::max(ms_since(t0) / calibration, 1e-6);
  timing.batch = std::uint64_t(std::clamp(std::ceil(options.astar_sample_ms / each_ms), 1.0, 1e7));
  std::vector<double> samples;
  for (int r = 0; r < options.repeat && !cancelled(options.planner); ++r) {
    t0 = Clock::now();
    for (std::uint64_t b = 0; b < timing.batch; ++b) {
      benchmark_guard(astar.search(*start, *goal, quiet).cost);
    }
    samples.push_back(ms_since(t0) / double(timing.batch));
  }
  timing.time_ms = summarize(samples);
  timing.expansions_per_s = rate_of(double(timing.expanded), timing.time_ms);
  report(options, scenario.name + ": plain A* " + index_text(timing.start) + " to " +
                      index_text(timing.goal) + ": " + timing.status + ", " +
                      fixed(timing.cost_m, 1) + " m, " + std::to_string(timing.expanded) +
                      " expanded, " + fixed(timing.time_ms.median * 1e3, 1) +
                      " us per search (batches of " + std::to_string(timing.batch) + ")");
  return timing;
}

// One plan as PlanningSession::plan makes it (search, re-evaluation, smoothing), with the two
// phases timed apart.
struct Sample {
  Plan plan;
  double search_ms = 0.0;
  double postprocess_ms = 0.0;
};

Sample plan_once(const PlanningSession& session, const PlannerOptions& options) {
  Sample sample;
  Plan& plan = sample.plan;
  plan.scenario = session.scenario().name;
  plan.modes = options.modes.name;
  plan.execution_model = options.execution_model;
  auto t0 = Clock::now();
  const SearchResult search = StrategyPlanner(session.context()).solve(options);
  sample.search_ms = ms_since(t0);
  plan.status = search.status;
  plan.reason = search.reason;
  plan.message = search.message;
  plan.stats = search.stats;
  if (search.path.empty()) return sample;
  t0 = Clock::now();
  PathEvaluation raw = evaluate_path(session.context(), search.path, options.execution_model);
  if (!raw.valid) {
    plan.status = PlanStatus::kNoPath;
    plan.reason = PlanReason::kReevaluationFailed;
    plan.message = "internal error: the searched path fails re-evaluation: " + raw.problem;
  } else {
    plan.raw = std::move(raw.path);
    if (plan.status == PlanStatus::kFound) {
      if (options.smooth) {
        SmoothingResult smoothed =
            smooth_path(session.context(), search.path, search.modes, options.execution_model);
        plan.smoothed = std::move(smoothed.evaluation.path);
      } else {
        plan.smoothed = plan.raw;
      }
    }
  }
  sample.postprocess_ms = ms_since(t0);
  return sample;
}

TimingRow time_run(const PlanningSession& session, const PlannerOptions& run,
                   const AStarTiming& astar, const DijkstraTiming& dijkstra,
                   const TimingOptions& options, const std::string& counter) {
  TimingRow row;
  row.scenario = session.scenario().name;
  row.modes = run.modes.name;
  row.execution_model = run.execution_model;
  std::vector<double> search, loop, post, total;
  for (int r = 0; r < options.repeat; ++r) {
    if (r > 0 && cancelled(run)) break;
    const Sample sample = plan_once(session, run);
    const Plan& plan = sample.plan;
    if (r == 0) {
      row.status = plan.status;
      row.message = plan.message;
      row.cost_m3 = plan.status == PlanStatus::kFound ? plan.smoothed.cost_m3 : 0.0;
      row.expanded = plan.stats.expanded;
      row.generated = plan.stats.generated;
      row.edges_evaluated = plan.stats.edges_evaluated;
      row.peak_bytes = plan.stats.peak_bytes;
    } else if (plan.status != row.status || plan.stats.expanded != row.expanded ||
               plan.stats.generated != row.generated ||
               plan.stats.edges_evaluated != row.edges_evaluated ||
               (plan.status == PlanStatus::kFound && plan.smoothed.cost_m3 != row.cost_m3)) {
      // Budgets by time or an interruption legitimately differ; anything else is a bug.
      row.repeatable = false;
    }
    search.push_back(sample.search_ms);
    loop.push_back(plan.stats.time_ms);
    post.push_back(sample.postprocess_ms);
    total.push_back(sample.search_ms + sample.postprocess_ms);
    ++row.samples;
    report(options, counter + " " + row.scenario + " " + row.modes + " " +
                        std::string(to_string(row.execution_model)) + " " + std::to_string(r + 1) +
                        "/" + std::to_string(options.repeat) + ": " +
                        std::string(to_string(plan.status)) + ", " + fixed(total.back(), 1) +
                        " ms (search " + fixed(sample.search_ms, 1) + " ms, " +
                        std::to_string(plan.stats.expanded) + " expanded)");
  }
  row.search_ms = summarize(search);
  row.search_loop_ms = summarize(loop);
  row.postprocess_ms = summarize(post);
  row.total_ms = summarize(total);
  row.expansions_per_s = rate_of(double(row.expanded), row.search_ms);
  row.edges_per_s = rate_of(double(row.edges_evaluated), row.search_ms);
  if (row.generated > 0)
    row.peak_bytes_per_generated = double(row.peak_bytes) / double(row.generated);
  if (astar.time_ms.median > 0.0) {
    row.ratio_total = row.total_ms.median / astar.time_ms.median;
    row.ratio_search = row.search_ms.median / astar.time_ms.median;
  }
  if (dijkstra.time_ms.median > 0.0) {
    row.ratio_dijkstra_total = row.total_ms.median / dijkstra.time_ms.median;
    row.ratio_dijkstra_search = row.search_ms.median / dijkstra.time_ms.median;
  }
  return row;
}

// Milliseconds to 0.1 us, or finer for the plain A*'s searches of a few microseconds.
Json summary_json(const TimeSummary& s, int decimals = 4) {
  Json j;
  j["median"] = round_to(s.median, decimals);
  j["min"] = round_to(s.min, decimals);
  return j;
}

Json rate_json(const RateSummary& s) {
  Json j;
  j["median"] = std::round(s.median);
  j["max"] = std::round(s.max);
  return j;
}

Json index_json(const NodeIndex& n) { return Json::array({n.i, n.j, n.k}); }

}  // namespace

TimeSummary summarize(std::vector<double> samples) {
  TimeSummary s;
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  s.median = n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  s.min = samples.front();
  return s;
}

std::vector<double> load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return {};
  return {a, b, c};
}

MachineInfo machine_info() {
  MachineInfo info;
  info.nproc = int(std::max(0L, sysconf(_SC_NPROCESSORS_ONLN)));
  info.cpu_model = read_cpu_model();
  info.compiler = compiler_version();
  info.build_type = CORRIDOR_BUILD_TYPE;
#ifdef NDEBUG
  info.assertions = false;
#else
  info.assertions = true;
#endif
  info.load_average_start = load_average();
  info.date_utc = utc_now();
  return info;
}

Result<TimingResult> run_timing(std::span<const Scenario> scenarios, const TimingOptions& options) {
  if (options.repeat < 1) {
    return make_error(ErrorCode::kInvalidInput,
                      "timing: repeat must be at least 1, got " + std::to_string(options.repeat));
  }
  if (options.mode_sets.empty() || options.execution_models.empty()) {
    return make_error(ErrorCode::kInvalidInput,
                      "timing: at least one mode set and one execution model are needed");
  }
  if (!(options.astar_sample_ms > 0.0) || !std::isfinite(options.astar_sample_ms)) {
    return make_error(ErrorCode::kInvalidInput, "timing: the A* sample time must be positive");
  }
  TimingResult result;
  result.machine = machine_info();
  result.repeat = options.repeat;
  result.planner = options.planner;
  result.planner.cancel = nullptr;
  result.astar_sample_ms = options.astar_sample_ms;
  const std::size_t total =
      scenarios.size() * options.mode_sets.size() * options.execution_models.size();
  std::size_t done = 0;
  for (const Scenario& scenario : scenarios) {
    if (cancelled(options.planner)) break;
    ScenarioTiming timed;
    timed.scenario = scenario.name;
    timed.file = scenario.source;
    timed.setup = time_setup(scenario, options, timed.dijkstra.nodes_settled);
    timed.dijkstra.time_ms = timed.setup.cost_to_go_ms;
    if (cancelled(options.planner)) break;
    const PlanningSession session(scenario);
    timed.setup.session_ms = session.setup_ms();
    timed.nodes = session.map().geometry().node_count();
    timed.occupied = session.map().occupied_count();
    timed.astar = time_astar(session, options);
    result.scenarios.push_back(timed);
    for (ExecutionModelKind model : options.execution_models) {
      for (const ModeSet& modes : options.mode_sets) {
        if (cancelled(options.planner)) break;
        PlannerOptions run = options.planner;
        run.modes = modes;
        run.execution_model = model;
        const std::string counter =
            "[" + std::to_string(++done) + "/" + std::to_string(total) + "]";
        result.rows.push_back(
            time_run(session, run, timed.astar, timed.dijkstra, options, counter));
      }
    }
  }
  result.interrupted = cancelled(options.planner);
  result.machine.load_average_end = load_average();
  result.process_peak_rss_mib = peak_rss_mib();
  return result;
}

Result<TimingResult> run_timing(const TimingOptions& options) {
  std::vector<Scenario> scenarios;
  for (const std::string& file : options.scenarios) {
    auto scenario = load_scenario(file, {options.max_nodes});
    if (!scenario) return scenario.error();
    scenarios.push_back(std::move(*scenario));
  }
  return run_timing(scenarios, options);
}

std::string timing_json(const TimingResult& result) {
  Json root;
  root["format"] = "corridor-timing/1";
  Json machine;
  machine["nproc"] = result.machine.nproc;
  machine["cpu_model"] = result.machine.cpu_model;
  machine["compiler"] = result.machine.compiler;
  machine["build_type"] = result.machine.build_type;
  machine["assertions"] = result.machine.assertions;
  machine["load_average_start"] = result.machine.load_average_start;
  machine["load_average_end"] = result.machine.load_average_end;
  machine["date_utc"] = result.machine.date_utc;
  machine["process_peak_rss_mib"] = round_to(result.process_peak_rss_mib, 1);
  root["machine"] = machine;
  Json settings;
  settings["repeat"] = result.repeat;
  settings["threads"] = 1;
  settings["smooth"] = result.planner.smooth;
  settings["max_expansions"] = result.planner.max_expansions;
  settings["time_limit_s"] = result.planner.time_limit_s;
  settings["memory_limit_mib"] = result.planner.memory_limit_bytes >> 20;
  settings["astar_sample_ms"] = result.astar_sample_ms;
  root["settings"] = settings;
  root["interrupted"] = result.interrupted;

  Json scenarios = Json::array();
  for (const ScenarioTiming& s : result.scenarios) {
    Json j;
    j["scenario"] = s.scenario;
    j["file"] = s.file;
    j["nodes"] = s.nodes;
    j["occupied"] = s.occupied;
    Json setup;
    setup["map"] = summary_json(s.setup.map_ms);
    setup["availability"] = summary_json(s.setup.availability_ms);
    setup["distance_field"] = summary_json(s.setup.distance_field_ms);
    setup["cost_to_go"] = summary_json(s.setup.cost_to_go_ms);
    setup["total"] = summary_json(s.setup.total_ms);
    setup["session"] = round_to(s.setup.session_ms, 4);
    j["setup_ms"] = setup;
    Json astar;
    astar["status"] = s.astar.status;
    if (!s.astar.message.empty()) astar["message"] = s.astar.message;
    astar["start"] = index_json(s.astar.start);
    astar["goal"] = index_json(s.astar.goal);
    astar["cost_m"] = s.astar.cost_m;
    astar["path_nodes"] = s.astar.path_nodes;
    astar["expanded"] = s.astar.expanded;
    astar["generated"] = s.astar.generated;
    astar["build_ms"] = round_to(s.astar.build_ms, 4);
    astar["batch"] = s.astar.batch;
    astar["time_ms"] = summary_json(s.astar.time_ms, 6);
    astar["expansions_per_s"] = rate_json(s.astar.expansions_per_s);
    j["astar"] = astar;
    Json dijkstra;
    dijkstra["nodes_settled"] = s.dijkstra.nodes_settled;
    dijkstra["time_ms"] = summary_json(s.dijkstra.time_ms);
    j["dijkstra"] = dijkstra;
    scenarios.push_back(j);
  }
  root["scenarios"] = scenarios;

  Json rows = Json::array();
  for (const TimingRow& row : result.rows) {
    Json j;
    j["scenario"] = row.scenario;
    j["modes"] = row.modes;
    j["execution_model"] = std::string(to_string(row.execution_model));
    j["status"] = std::string(to_string(row.status));
    if (!row.message.empty()) j["message"] = row.message;
    j["cost_m3"] = row.cost_m3;
    j["expanded"] = row.expanded;
    j["generated"] = row.generated;
    j["edges_evaluated"] = row.edges_evaluated;
    j["peak_bytes"] = row.peak_bytes;
    j["peak_mib"] = round_to(double(row.peak_bytes) / double(1 << 20), 2);
    j["peak_bytes_per_generated"] = round_to(row.peak_bytes_per_generated, 1);
    j["repeatable"] = row.repeatable;
    j["samples"] = row.samples;
    Json time;
    time["search"] = summary_json(row.search_ms);
    time["search_loop"] = summary_json(row.search_loop_ms);
    time["postprocess"] = summary_json(row.postprocess_ms);
    time["total"] = summary_json(row.total_ms);
    j["time_ms"] = time;
    j["expansions_per_s"] = rate_json(row.expansions_per_s);
    j["edges_per_s"] = rate_json(row.edges_per_s);
    Json ratio;
    ratio["total"] = round_to(row.ratio_total, 2);
    ratio["search"] = round_to(row.ratio_search, 2);
    j["ratio_to_astar"] = ratio;
    Json to_dijkstra;
    to_dijkstra["total"] = round_to(row.ratio_dijkstra_total, 3);
    to_dijkstra["search"] = round_to(row.ratio_dijkstra_search, 3);
    j["ratio_to_dijkstra"] = to_dijkstra;
    rows.push_back(j);
  }
  root["rows"] = rows;
  // Replace rather than throw on text that is not UTF-8 (a CPU model, a scenario name).
  return root.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string timing_table(const TimingResult& result) {
  const MachineInfo& m = result.machine;
  const auto loads = [](const std::vector<double>& l) {
    if (l.size() < 3) return std::string("?");
    return fixed(l[0], 2) + " " + fixed(l[1], 2) + " " + fixed(l[2], 2);
  };
  std::string text = "Machine: " + std::to_string(m.nproc) + " x " +
                     (m.cpu_model.empty() ? std::string("unknown CPU") : m.cpu_model) + ", " +
                     m.compiler + ", " + (m.build_type.empty() ? "unknown build" : m.build_type) +
                     (m.assertions ? " with assertions" : "") + "; load average " +
                     loads(m.load_average_start) + " at start, " + loads(m.load_average_end) +
                     " at end; " + m.date_utc + ". " + std::to_string(result.repeat) +
                     " repetitions per run, one thread, one run at a time" +
                     (result.interrupted ? "; INTERRUPTED: partial results" : "") + ".\n\n";

  text +=
      "| scenario | nodes | set-up (ms) | availability | distance field | cost-to-go | A* status | "
      "A* cost (m) | A* expanded | A* time (ms) | A* expansions/s | Dijkstra nodes | Dijkstra (ms) "
      "|\n"
      "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const ScenarioTiming& s : result.scenarios) {
    text += "| " + s.scenario + " | " + std::to_string(s.nodes) + " | " +
            fixed(s.setup.total_ms.median, 1) + " | " + fixed(s.setup.availability_ms.median, 1) +
            " | " + fixed(s.setup.distance_field_ms.median, 1) + " | " +
            fixed(s.setup.cost_to_go_ms.median, 1) + " | " + s.astar.status + " | " +
            fixed(s.astar.cost_m, 1) + " | " + std::to_string(s.astar.expanded) + " | " +
            fixed(s.astar.time_ms.median, 4) + " | " + si(s.astar.expansions_per_s.median) + " | " +
            std::to_string(s.dijkstra.nodes_settled) + " | " + fixed(s.dijkstra.time_ms.median, 1) +
            " |\n";
  }
  text +=
      "\n| scenario | modes | model | status | expanded | generated | edges | search (ms) | "
      "re-eval + smoothing (ms) | total (ms) | min total (ms) | expansions/s | edges/s | "
      "peak (MiB) | bytes/generated | x A* | x Dijkstra |\n"
      "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const TimingRow& row : result.rows) {
    text +=
        "| " + row.scenario + " | " + row.modes + " | " +
        std::string(to_string(row.execution_model)) + " | " + std::string(to_string(row.status)) +
        (row.repeatable ? "" : " (varied)") + " | " + std::to_string(row.expanded) + " | " +
        std::to_string(row.generated) + " | " + std::to_string(row.edges_evaluated) + " | " +
        fixed(row.search_ms.median, 1) + " | " + fixed(row.postprocess_ms.median, 1) + " | " +
        fixed(row.total_ms.median, 1) + " | " + fixed(row.total_ms.min, 1) + " | " +
        si(row.expansions_per_s.median) + " | " + si(row.edges_per_s.median) + " | " +
        fixed(double(row.peak_bytes) / (1 << 20), 1) + " | " +
        fixed(row.peak_bytes_per_generated, 0) + " | " +
        (row.ratio_total > 0.0 ? fixed(row.ratio_total, 0) : std::string("-")) + " | " +
        (row.ratio_dijkstra_total > 0.0 ? fixed(row.ratio_dijkstra_total, 2) : std::string("-")) +
        " |\n";
  }
  text +=
      "\nTimes are medians of the repetitions; x A* is the median total planning time over "
      "the plain A*'s median on the same lattice, start and goal; x Dijkstra is it over the median "
      "of a full 26-connected Dijkstra over the same lattice (the cost-to-go table, every node "
      "S fits) in the same run.\n";
  return text;
}

}  // namespace corridor
