// `corridor replan PLAN --scenario S --at-node K --event E[,E...] -o NEW.json`: plans again from
// node K of a plan being flown, with what the vehicle observed (docs/replanning.md).
#include <chrono>
#include <cstdio>
#include <limits>

#include "commands.h"
#include "corridor/core/files.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/replan.h"
#include "flags.h"
#include "report_text.h"

namespace corridor::app {
namespace {

struct ReplanFlags {
  std::string plan;
  std::string scenario;
  std::optional<std::size_t> at_node;
  std::optional<double> at_time_s;
  std::vector<std::string> events;
  std::string output;
  std::string prepared;
  bool always_search = false;
  bool record_time = false;
  double time_limit_s = 0.0;
  double suboptimality = 1.0;
  double deadline_ms = 0.0;               // --deadline-ms: anytime replan with a fallback
  std::uint64_t deadline_expansions = 0;  // --deadline-expansions: the same, deterministic
  std::vector<double> deadline_weights;   // --deadline-weights: its passes (default 3,1)
  int threads = default_map_threads();
  std::size_t max_nodes = default_max_nodes();
};

int fail(const std::string& message) {
  std::fprintf(stderr, "corridor replan: %s\n", message.c_str());
  return kExitBadInput;
}

int run_replan(const ReplanFlags& flags) {
  if (flags.at_node.has_value() == flags.at_time_s.has_value()) {
    return fail("give exactly one of --at-node K and --at-time T");
  }
  if (Status s = refuse_overwriting_inputs(flags.output,
                                           {flags.plan, flags.scenario, flags.prepared}, "-o");
      !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitBadInput;
  }
  std::vector<Observation> observations;
  for (const std::string& text : flags.events) {
    Result<std::vector<Observation>> parsed = parse_observations(text);
    if (!parsed) return fail("--event: " + parsed.error().message);
    observations.insert(observations.end(), parsed->begin(), parsed->end());
  }
  auto plan = read_plan(flags.plan);
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.error().message.c_str());
    return kExitBadInput;
  }
  std::optional<Plan> prepared;
  if (!flags.prepared.empty()) {
    auto read = read_plan(flags.prepared);
    if (!read) {
      std::fprintf(stderr, "%s\n", read.error().message.c_str());
      return kExitBadInput;
    }
    prepared = std::move(*read);
  }
  ScenarioLimits limits;
  limits.max_nodes = flags.max_nodes;
  auto scenario = load_scenario(flags.scenario, limits);
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return kExitBadInput;
  }
  if (plan->scenario != scenario->name) {
    return fail(flags.plan + " was planned for scenario '" + plan->scenario + "', but " +
                flags.scenario + " is scenario '" + scenario->name + "'");
  }
  ReplanRequest request;
  if (flags.at_node) {
    request.at_node = *flags.at_node;
  } else {
    // The node the vehicle reaches next: the first at or after the time.
    const auto& nodes = plan->smoothed.nodes;
    std::size_t k = 0;
    while (k < nodes.size() && nodes[k].t_s < *flags.at_time_s) ++k;
    if (k == nodes.size()) {
      return fail("--at-time " + std::to_string(*flags.at_time_s) + ": the plan ends at " +
                  std::to_string(nodes.empty() ? 0.0 : nodes.back().t_s) + " s");
    }
    request.at_node = k;
  }
  request.observations = std::move(observations);
  request.keep_valid_remainder = !flags.always_search;
  if (prepared) request.prepared = &*prepared;
  request.search.time_limit_s = flags.time_limit_s;
  request.search.suboptimality = flags.suboptimality;
  request.search.cancel = &interrupted();
  if (flags.deadline_ms > 0.0 || flags.deadline_expansions > 0 || !flags.deadline_weights.empty()) {
    ReplanDeadline deadline;
    deadline.ms = flags.deadline_ms;
    deadline.expansions = flags.deadline_expansions;
    if (!flags.deadline_weights.empty()) {
      for (std::size_t i = 1; i < flags.deadline_weights.size(); ++i) {
        if (!(flags.deadline_weights[i] < flags.deadline_weights[i - 1])) {
          return fail("--deadline-weights: expected decreasing weights >= 1 (e.g. 3,1.5,1)");
        }
      }
      deadline.weights = flags.deadline_weights;
    }
    if (flags.suboptimality != 1.0) {
      return fail(
          "--suboptimality and --deadline-*: give one (the deadline replan chooses its "
          "weights, --deadline-weights)");
    }
    request.deadline = std::move(deadline);
  }

  const double t0 =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  SessionOptions session_options;
  session_options.threads = flags.threads;
  const PlanningSession session(std::move(*scenario), session_options);
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
          .count() -
      t0;
  const ReplanSession replanner(session);
  Result<ReplanResult> result = replanner.replan(*plan, request);
  if (!result)
    return fail("--at-node " + std::to_string(request.at_node) + ": " + result.error().message);
  const Plan& out = result->plan;
  std::printf(
      "replan     from node %zu (t = %.1f s) with %zu observation(s): %s; set-up %.0f ms, "
      "replan %.1f ms (maps %.1f ms)\n",
      request.at_node, out.replan ? out.replan->from_t_s : 0.0,
      out.replan ? out.replan->observations.size() : 0,
      result->kept       ? "the rest of the plan still flies, kept"
      : result->prepared ? "the prepared replan still holds, no search"
                         : "searched again",
      setup_ms, result->total_ms, result->maps_ms);
  if (result->ins_only_nodes > 0) {
    std::printf("bound      %zu INS-only nodes, %zu of them blocked (no belief fits)%s, %.1f ms\n",
                result->ins_only_nodes, result->drift_blocked_nodes,
                result->drift_bound ? "" : ": the S-only table serves", result->bound_ms);
  }
  if (out.replan && out.replan->deadline) {
    const DeadlineSummary& d = *out.replan->deadline;
    std::printf("deadline   %s; %zu pass(es), %llu states expanded", d.outcome.c_str(), d.passes,
                static_cast<unsigned long long>(d.expanded));
    if (d.factor) std::printf("; cost at most %.3f x the exact replan's", *d.factor);
    std::printf("\n");
    for (const ReplanPass& pass : result->passes) {
      std::printf("pass       w = %g: %s, %llu expanded, %.1f ms\n", pass.weight,
                  std::string(to_string(pass.status)).c_str(),
                  static_cast<unsigned long long>(pass.expanded), pass.ms);
    }
  }
  print_plan_summary(out, stdout);
  if (!flags.output.empty()) {
    if (Status written = write_plan(out, flags.output, {.record_time = flags.record_time});
        !written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return written.error().code == ErrorCode::kInternal ? kExitInternal : kExitIo;
    }
    std::printf("wrote      %s\n", flags.output.c_str());
  }
  switch (out.status) {
    case PlanStatus::kFound:
      return kExitOk;
    case PlanStatus::kNoPath:
      std::fprintf(stderr, "corridor replan: %s\n", out.message.c_str());
      return kExitNoPath;
    case PlanStatus::kBudgetExceeded:
      std::fprintf(stderr, "corridor replan: %s\n", out.message.c_str());
      return interrupted().load() ? kExitInterrupted : kExitBudget;
  }
  return kExitInternal;
}

}  // namespace

void add_replan_command(CLI::App& app) {
  auto flags = std::make_shared<ReplanFlags>();
  auto* cmd = app.add_subcommand(
      "replan",
      "Plan again in flight from node K of a plan with what the vehicle observed (GPS lost, a "
      "landmark or wall missing, a mode failed); the new plan starts at node K with its belief. "
      "Exit 0 found, 1 bad input, 2 no path, 3 budget exceeded, 4 cannot write.");
  cmd->add_option("plan", flags->plan, "The plan being flown (corridor-plan/1 JSON)")->required();
  cmd->add_option("--scenario", flags->scenario, "The scenario file the plan was made for")
      ->required();
  cmd->add_option("--at-node", flags->at_node,
                  "Replan from this smoothed node (0 is the start; the goal cannot be)")
      ->check(integer_in(0, 1u << 30));
  cmd->add_option("--at-time", flags->at_time_s,
                  "Replan from the first smoothed node reached at or after this mission time, s")
      ->check(number_in(0.0, kMaxSeconds));
  cmd->add_option("--event", flags->events,
                  "What was observed (repeatable, or comma-separated): gps-lost[:box=X0/Y0/Z0/X1/"
                  "Y1/Z1], landmark-missing:ID, wall-missing[:near=X/Y/Z][:radius=R], "
                  "mode-failed:MODE[:box=...] (docs/replanning.md)");
  cmd->add_option("-o,--output", flags->output, "Write the new plan (corridor-plan/1 JSON) here");
  cmd->add_option("--prepared", flags->prepared,
                  "A replan made ahead of the event (corridor replan of the same plan, node and "
                  "events): returned without a search when it still re-evaluates from the belief "
                  "at K");
  cmd->add_flag("--always-search", flags->always_search,
                "Search even when the rest of the plan still flies under the observations");
  cmd->add_option("--time-limit", flags->time_limit_s,
                  "Stop the search after this many seconds with budget_exceeded (0: no limit)")
      ->check(number_in(0.0, kMaxSeconds))
      ->capture_default_str();
  cmd->add_option("--suboptimality", flags->suboptimality,
                  "Weighted A* for the search from K: the new plan costs at most this factor "
                  "times the exact replan's (1: exact; docs/replanning.md)")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--deadline-ms", flags->deadline_ms,
                  "Answer within this many ms: anytime passes of decreasing weight, the best plan "
                  "with the factor it proves, else the fallback (prepared path, INS-only descent; "
                  "docs/replanning.md)")
      ->check(number_in(0.0, kMaxSeconds * 1e3));
  cmd->add_option("--deadline-expansions", flags->deadline_expansions,
                  "The same within this many expansions over all passes (deterministic bytes)")
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  cmd->add_option("--deadline-weights", flags->deadline_weights,
                  "The deadline replan's pass weights, decreasing, each >= 1 (default 3,1)")
      ->delimiter(',')
      ->check(CLI::Range(1.0, 1e6));
  cmd->add_flag("--record-time", flags->record_time,
                "Write the replanning time into the plan file (stats.time_ms)");
  cmd->add_option("--threads", flags->threads, "Threads for the availability maps")
      ->check(integer_in(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-nodes", flags->max_nodes, "Refuse maps with more nodes than this")
      ->check(integer_in(1, kMaxNodesLimit))
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_replan(*flags); });
}

}  // namespace corridor::app
