// Speed of the strategy planner on the scenario suite, next to the plain A* on the same lattice
// (issue 6: TEST4 `joint` within 10 times the plain A* and under 1 s on every 101 x 101 x 14
// scenario, downtown under 5 s; single thread).
//
// - Plan/<scenario>/<modes>/joint: PlanningSession::plan (search, re-evaluation of the path,
//   smoothing) for TEST4 and TEST1 with the joint execution model. The session (map,
//   availability maps, distance field, cost-to-go table) is built once per scenario, outside the
//   timed loop, and shared by the benchmarks of that scenario.
// - PlainAStar/<scenario>: baseline::GridAStar between the lattice nodes of the scenario's start
//   and goal, occupied nodes blocked, costs in metres (the planner is built outside the loop).
// - SessionSetup/<scenario>: building the PlanningSession itself.
//
// A plan takes up to seconds (downtown about 10 s before issue 6's work), so the benchmarks of
// the 101 x 101 x 14 scenarios run for a minimum time of 2 s (one iteration while a plan takes
// longer, more as it gets faster) and downtown's run exactly one iteration: the whole binary stays
// within a few minutes. For medians over repetitions use --benchmark_repetitions=N, or
// `corridor bench --timing` (which also splits search from post-processing).
//
// Scenario files are read from $CORRIDOR_SCENARIO_DIR, else from the source tree's scenarios/
// (CORRIDOR_SCENARIO_DIR, defined by the build). Counters: expansions and generated per plan,
// edges_per_s and expansions_per_s (rates per CPU second, as Google Benchmark computes them),
// peak_MiB (the search's peak memory, the largest over the iterations).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "corridor/baseline/grid_astar.h"
#include "corridor/baseline/voxel_grid.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "scenario_dir.h"

namespace corridor {
namespace {

using bench::scenario_dir;

struct LoadedSession {
  std::string error;  // empty when loaded
  std::unique_ptr<PlanningSession> session;
};

// One session per scenario for the whole binary: built on first use, outside every timed loop.
LoadedSession& session_of(const std::string& name) {
  static std::map<std::string, LoadedSession> sessions;
  auto it = sessions.find(name);
  if (it != sessions.end()) return it->second;
  LoadedSession loaded;
  auto scenario = load_scenario((scenario_dir() / (name + ".yaml")).string());
  if (!scenario) {
    loaded.error = scenario.error().message + " (set CORRIDOR_SCENARIO_DIR)";
  } else {
    loaded.session = std::make_unique<PlanningSession>(std::move(*scenario));
  }
  return sessions.emplace(name, std::move(loaded)).first->second;
}

void BM_Plan(benchmark::State& state, const std::string& name, const std::string& modes) {
  LoadedSession& loaded = session_of(name);
  if (!loaded.session) {
    state.SkipWithError(loaded.error.c_str());
    return;
  }
  PlannerOptions options;
  options.modes = *parse_mode_set(modes);
  options.execution_model = ExecutionModelKind::kJoint;
  std::uint64_t expanded = 0, generated = 0, edges = 0, peak = 0;
  for (auto _ : state) {
    const Plan plan = loaded.session->plan(options);
    if (plan.status != PlanStatus::kFound) {
      state.SkipWithError(("no plan: " + plan.message).c_str());
      return;
    }
    expanded += plan.stats.expanded;
    generated += plan.stats.generated;
    edges += plan.stats.edges_evaluated;
    peak = std::max(peak, plan.stats.peak_bytes);
    benchmark::DoNotOptimize(plan.smoothed.cost_m3);
  }
  using benchmark::Counter;
  state.counters["expansions"] = Counter(double(expanded), Counter::kAvgIterations);
  state.counters["generated"] = Counter(double(generated), Counter::kAvgIterations);
  state.counters["edges_per_s"] = Counter(double(edges), Counter::kIsRate);
  state.counters["expansions_per_s"] = Counter(double(expanded), Counter::kIsRate);
  state.counters["peak_MiB"] = Counter(double(peak) / double(1 << 20));
}

void BM_PlainAStar(benchmark::State& state, const std::string& name) {
  LoadedSession& loaded = session_of(name);
  if (!loaded.session) {
    state.SkipWithError(loaded.error.c_str());
    return;
  }
  const PlanningSession& session = *loaded.session;
  const LatticeGeometry& geometry = session.map().geometry();
  const auto start = geometry.nearest(session.scenario().start);
  const auto goal = geometry.nearest(session.scenario().goal);
  auto grid = baseline::voxel_grid_from(session.map());
  if (!start || !goal || !grid) {
    state.SkipWithError("start or goal outside the lattice, or the grid cannot be built");
    return;
  }
  baseline::GridAStar astar(std::move(grid).value(), baseline::lattice_move_costs(geometry));
  std::uint64_t expanded = 0;
  for (auto _ : state) {
    const baseline::GridSearchResult result = astar.search(*start, *goal, {false, 0});
    if (result.status != baseline::GridSearchStatus::kFound) {
      state.SkipWithError("the plain A* found no path");
      return;
    }
    expanded += result.expanded;
    benchmark::DoNotOptimize(result.cost);
  }
  using benchmark::Counter;
  state.counters["expansions"] = Counter(double(expanded), Counter::kAvgIterations);
  state.counters["expansions_per_s"] = Counter(double(expanded), Counter::kIsRate);
}

void BM_SessionSetup(benchmark::State& state, const std::string& name) {
  auto scenario = load_scenario((scenario_dir() / (name + ".yaml")).string());
  if (!scenario) {
    state.SkipWithError(scenario.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    const PlanningSession session(*scenario);
    benchmark::DoNotOptimize(session.setup_ms());
  }
}

// The suite of scenarios/ (example.yaml is a teaching file, not part of the benchmark).
struct SuiteScenario {
  const char* name;
  bool large;  // one plan takes many seconds: exactly one iteration
};
constexpr SuiteScenario kSuite[] = {
    {"wall", false}, {"gap", false}, {"canyon", false}, {"field", false}, {"downtown", true}};

const bool registered = [] {
  for (const SuiteScenario& s : kSuite) {
    const std::string name = s.name;
    for (const char* modes : {"TEST4", "TEST1"}) {
      auto* b = benchmark::RegisterBenchmark(("Plan/" + name + "/" + modes + "/joint").c_str(),
                                             BM_Plan, name, std::string(modes));
      b->Unit(benchmark::kMillisecond);
      if (s.large) {
        b->Iterations(1);
      } else {
        b->MinTime(2.0);
      }
    }
    benchmark::RegisterBenchmark(("PlainAStar/" + name).c_str(), BM_PlainAStar, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("SessionSetup/" + name).c_str(), BM_SessionSetup, name)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
  return true;
}();

}  // namespace
}  // namespace corridor
