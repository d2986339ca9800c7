// Speed of the label-set searches of issue 17 against the single-label search (docs/model.md
// sections 8a and 8b; the goal: within 3 x the single-label search's time) on the four suite
// scenarios, TEST4, joint execution model, raw search only (no smoothing, so the numbers are the
// search's and the path's re-evaluation):
//
// - Search/<scenario>/single: the paper's search (`--search single`, the default);
// - Search/<scenario>/pareto: the multi-label search with the default cap K = 3 (`--search
// pareto`);
// - Search/<scenario>/pareto_K<k>: the same with the cap K = k (`--pareto-max-labels k`);
// - Search/<scenario>/risk: the single-label search with the chance constraint `--risk 1e-2`;
// - Search/<scenario>/pareto_risk: the Pareto search (K = 3) with it (`--search pareto --risk
// 1e-2`).
//
// The session (map, availability maps, distance field, cost-to-go) is built once per scenario
// outside the timed loop. Counters (of the last iteration): labels (stored),
// labels_per_state (the most one state held), expanded, edges (propagations). Run with
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians; all cases of
// one scenario in one run, so that their ratios see the same machine load.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "scenario_dir.h"

namespace corridor {
namespace {

using bench::scenario_dir;

// One session per scenario for the whole binary, built on first use outside every timed loop;
// null (with the reason in `error`) when the file does not load.
const PlanningSession* session_of(const std::string& name, std::string& error) {
  static std::map<std::string, std::unique_ptr<PlanningSession>> sessions;
  static std::map<std::string, std::string> errors;
  if (auto it = sessions.find(name); it != sessions.end()) {
    error = errors[name];
    return it->second.get();
  }
  auto scenario = load_scenario((scenario_dir() / (name + ".yaml")).string());
  std::unique_ptr<PlanningSession> session;
  if (!scenario) {
    errors[name] = scenario.error().message + " (set CORRIDOR_SCENARIO_DIR)";
  } else {
    session = std::make_unique<PlanningSession>(std::move(*scenario));
  }
  error = errors[name];
  return sessions.emplace(name, std::move(session)).first->second.get();
}

struct Variant {
  const char* name;
  SearchKind search;
  std::uint32_t cap;  // 0: PlannerOptions' default
  bool risk;
};

void BM_Search(benchmark::State& state, const std::string& scenario, Variant variant) {
  std::string error;
  const PlanningSession* session = session_of(scenario, error);
  if (session == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST4");
  options.execution_model = ExecutionModelKind::kJoint;
  options.smooth = false;
  options.search = variant.search;
  if (variant.cap != 0) options.pareto_max_labels = variant.cap;
  if (variant.risk) options.risk = 1e-2;
  Plan plan;
  for (auto _ : state) {
    plan = session->plan(options);
    benchmark::DoNotOptimize(plan.raw.cost_m3);
  }
  if (plan.status != PlanStatus::kFound) {
    state.SkipWithError(("no plan: " + plan.message).c_str());
    return;
  }
  state.counters["labels"] = double(plan.stats.labels);
  state.counters["labels_per_state"] = double(plan.stats.max_labels_per_state);
  state.counters["expanded"] = double(plan.stats.expanded);
  state.counters["edges"] = double(plan.stats.edges_evaluated);
}

const bool registered = [] {
  const Variant variants[] = {{"single", SearchKind::kSingle, 0, false},
                              {"pareto", SearchKind::kPareto, 0, false},
                              {"pareto_K1", SearchKind::kPareto, 1, false},
                              {"pareto_K2", SearchKind::kPareto, 2, false},
                              {"risk", SearchKind::kSingle, 0, true},
                              {"pareto_risk", SearchKind::kPareto, 0, true}};
  for (const char* scenario : {"wall", "gap", "canyon", "field"}) {
    for (const Variant& variant : variants) {
      benchmark::RegisterBenchmark(
          ("Search/" + std::string(scenario) + "/" + variant.name).c_str(),
          [scenario, variant](benchmark::State& s) { BM_Search(s, scenario, variant); })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0)
          ->UseRealTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace corridor
