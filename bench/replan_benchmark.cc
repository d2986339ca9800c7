// Replanning in flight (issue 18, docs/replanning.md): a replan against the same replan planned
// from scratch, on the suite's scenarios. The plan is TEST4 under the joint model; the replan
// starts at the smoothed node a third of the way along it.
//   Replan/<scenario>/<event>: ReplanSession::replan on the session of the first plan (maps,
//     distance field, cost-to-go, run-transfer tables kept; availability maps copied and edited).
//   Scratch/<scenario>/<event>: the same replan by a planner that has nothing: a new session
//     (map, availability maps, distance field, cost-to-go), then the replan.
//   Prepared/<scenario>/gps-lost: the replan given the same replan prepared ahead of the event.
//   Deadline/<scenario>/<event>/ms=D: the replan within D ms of wall clock (ReplanRequest::
//     deadline: anytime passes, else the fallback descent), D the target: 100 on the suite, 1000
//     on downtown; counters: the factor proven (0: no plan to the goal), plan, descent, passes.
// Events: `none` (the rest of the plan still flies: kept, no search), `gps-lost` (GPS lost
// everywhere from the node on: a search), exact and weighted (`/w=2`: the search from K with
// PlannerOptions::suboptimality 2, a plan costing at most twice the exact one's), and
// `gps-lost,mode-failed:optical_flow` (GPS and optical flow lost everywhere). `/plain`: the same
// replan without the event-aware cost-to-go (ReplanRequest::drift_bound false: the S-only
// table, the search before issue 18's bound), in the same run. Medians of repetitions are what
// docs/replanning.md reports.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/replan.h"

namespace corridor {
namespace {

std::filesystem::path scenario_dir() { return CORRIDOR_SCENARIO_DIR; }

struct Prepared {
  Scenario scenario;
  std::unique_ptr<PlanningSession> session;
  Plan plan;
};

// One session and plan per scenario, made once per binary run.
const Prepared* prepared(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[name];
  if (!slot) {
    auto scenario = load_scenario((scenario_dir() / (name + ".yaml")).string());
    if (!scenario) return nullptr;
    slot = std::make_unique<Prepared>();
    slot->scenario = *scenario;
    slot->session = std::make_unique<PlanningSession>(std::move(*scenario));
    PlannerOptions options;
    options.modes = *parse_mode_set("TEST4");
    slot->plan = slot->session->plan(options);
  }
  return slot.get();
}

// The scenario's session and plan, or null after marking the benchmark skipped.
const Prepared* planned_or_skip(benchmark::State& state, const std::string& name) {
  const Prepared* p = prepared(name);
  if (p == nullptr || p->plan.status != PlanStatus::kFound) {
    state.SkipWithError("no plan");
    return nullptr;
  }
  return p;
}

// `event` is `none`, or an event text with an optional `/w=W` for a weighted search from K or
// `/plain` for the search with the S-only table.
ReplanRequest request_for(const Plan& plan, const std::string& event) {
  ReplanRequest request;
  request.at_node = plan.smoothed.nodes.size() / 3;
  const std::size_t slash = event.find('/');
  const std::string text = event.substr(0, slash);
  const std::string option = slash == std::string::npos ? "" : event.substr(slash + 1);
  if (option.starts_with("w=")) request.search.suboptimality = std::stod(option.substr(2));
  request.drift_bound = option != "plain";
  if (text != "none") request.observations = *parse_observations(text);
  return request;
}

void BM_Replan(benchmark::State& state, const std::string& name, const std::string& event) {
  const Prepared* p = planned_or_skip(state, name);
  if (p == nullptr) return;
  const ReplanSession replanner(*p->session);
  const ReplanRequest request = request_for(p->plan, event);
  bool kept = false;
  bool found = false;
  double expanded = 0.0;
  for (auto _ : state) {
    Result<ReplanResult> result = replanner.replan(p->plan, request);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    kept = result->kept;
    found = result->plan.status == PlanStatus::kFound;
    expanded = double(result->plan.stats.expanded);
    benchmark::DoNotOptimize(result->plan.smoothed.cost_m3);
  }
  state.counters["kept"] = kept ? 1 : 0;
  // found 0: the answer is no_path (downtown after GPS loss: it must stay no_path).
  state.counters["found"] = found ? 1 : 0;
  state.counters["expanded"] = expanded;
}

// The replan with the same replan prepared ahead of the event (ReplanRequest::prepared, made once
// outside the timing): its re-evaluation from the belief at K replaces the search.
void BM_Prepared(benchmark::State& state, const std::string& name, const std::string& event) {
  const Prepared* p = planned_or_skip(state, name);
  if (p == nullptr) return;
  const ReplanSession replanner(*p->session);
  ReplanRequest request = request_for(p->plan, event);
  Result<ReplanResult> ahead = replanner.replan(p->plan, request);
  if (!ahead) {
    state.SkipWithError(ahead.error().message.c_str());
    return;
  }
  request.prepared = &ahead->plan;
  bool used = false;
  for (auto _ : state) {
    Result<ReplanResult> result = replanner.replan(p->plan, request);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    used = result->prepared;
    benchmark::DoNotOptimize(result->plan.smoothed.cost_m3);
  }
  state.counters["prepared"] = used ? 1 : 0;
}

// The replan within a deadline (ReplanRequest::deadline: `ms` of wall clock from the call):
// what came back and the factor it proves.
void BM_Deadline(benchmark::State& state, const std::string& name, const std::string& event,
                 double ms) {
  const Prepared* p = planned_or_skip(state, name);
  if (p == nullptr) return;
  const ReplanSession replanner(*p->session);
  ReplanRequest request = request_for(p->plan, event);
  request.deadline = ReplanDeadline{};
  request.deadline->ms = ms;
  double factor = 0.0, plan = 0.0, descent = 0.0, no_path = 0.0, passes = 0.0, expanded = 0.0,
         late = 0.0;
  for (auto _ : state) {
    Result<ReplanResult> result = replanner.replan(p->plan, request);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    const DeadlineSummary& d = *result->plan.replan->deadline;
    factor = d.factor.value_or(0.0);
    plan = result->plan.status == PlanStatus::kFound ? 1 : 0;
    descent = d.outcome == "descent" ? 1 : 0;
    no_path = d.outcome == "no_path" ? 1 : 0;
    passes = double(d.passes);
    expanded = double(d.expanded);
    late = std::max(late, result->total_ms - ms);
    benchmark::DoNotOptimize(result->plan.smoothed.cost_m3);
  }
  // factor 0: no plan to the goal came back; plan 1: one did (or the kept rest); descent 1: the
  // INS-only fallback descent came back instead; no_path 1: the exact pass proved none; late_ms:
  // how far past the deadline the replan returned (wall clock, the worst iteration; 0 when always
  // on time).
  state.counters["factor"] = factor;
  state.counters["plan"] = plan;
  state.counters["descent"] = descent;
  state.counters["no_path"] = no_path;
  state.counters["passes"] = passes;
  state.counters["expanded"] = expanded;
  state.counters["late_ms"] = std::max(0.0, late);
}

void BM_Scratch(benchmark::State& state, const std::string& name, const std::string& event) {
  const Prepared* p = planned_or_skip(state, name);
  if (p == nullptr) return;
  const ReplanRequest request = request_for(p->plan, event);
  for (auto _ : state) {
    const PlanningSession session(p->scenario);
    Result<ReplanResult> result = ReplanSession(session).replan(p->plan, request);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(result->plan.smoothed.cost_m3);
  }
}

const bool registered = [] {
  for (const char* scenario : {"wall", "gap", "canyon", "field", "downtown"}) {
    const std::string name = scenario;
    const bool large = name == "downtown";
    for (const char* event :
         {"none", "gps-lost", "gps-lost/plain", "gps-lost/w=2", "gps-lost,mode-failed:optical_flow",
          "gps-lost,mode-failed:optical_flow/plain"}) {
      for (const bool scratch : {false, true}) {
        if (scratch && std::string(event).ends_with("/plain")) continue;  // Scratch/<event>
        auto* b = benchmark::RegisterBenchmark(
            ((scratch ? "Scratch/" : "Replan/") + name + "/" + event).c_str(),
            scratch ? BM_Scratch : BM_Replan, name, std::string(event));
        b->Unit(benchmark::kMillisecond)->Repetitions(large ? 3 : 5)->ReportAggregatesOnly(true);
        if (large) b->Iterations(1);
      }
    }
    // The targets: 100 ms on the 101 x 101 x 14 maps, 1 s on downtown.
    const double deadline_ms = large ? 1000.0 : 100.0;
    for (const char* event : {"gps-lost", "gps-lost,mode-failed:optical_flow"}) {
      auto* b = benchmark::RegisterBenchmark(
          ("Deadline/" + name + "/" + event + "/ms=" + std::to_string(int(deadline_ms))).c_str(),
          BM_Deadline, name, std::string(event), deadline_ms);
      b->Unit(benchmark::kMillisecond)->Repetitions(large ? 3 : 5)->ReportAggregatesOnly(true);
      b->Iterations(large ? 1 : 3);
    }
    benchmark::RegisterBenchmark(("Prepared/" + name + "/gps-lost").c_str(), BM_Prepared, name,
                                 std::string("gps-lost"))
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(5)
        ->ReportAggregatesOnly(true);
  }
  return true;
}();

}  // namespace
}  // namespace corridor
