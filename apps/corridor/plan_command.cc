// `corridor plan SCENARIO`: plans one mode set and writes the plan file.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>

#include "commands.h"
#include "corridor/core/files.h"
#include "corridor/core/stop.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/contingency.h"
#include "corridor/pipeline/planning_session.h"
#include "flags.h"
#include "progress_display.h"
#include "report_text.h"

namespace corridor::app {
namespace {

// As the search writes a time limit ("%.3f").
std::string format_seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

struct PlanFlags {
  std::string scenario;
  std::string modes = "TEST4";
  std::string execution_model;  // empty: the scenario's
  std::string output;
  std::uint64_t max_expansions = 0;
  double time_limit_s = 0.0;
  double suboptimality = 1.0;
  std::uint64_t memory_limit_mib = 0;
  bool no_smooth = false;
  bool record_time = false;
  bool quiet = false;
  bool contingency = false;  // issue 18: prefer plans with an INS-only landing from every node
  double contingency_tolerance = 0.10;
  int threads = default_map_threads();
  std::size_t max_nodes = default_max_nodes();
  SearchFlags search;
};

// A plan with a status and no path: what a run writes when it ends before the search has one
// (a set-up stopped by a limit, out of memory). The file is a valid corridor-plan/1 one.
Plan status_plan(std::string scenario_name, const PlannerOptions& options, PlanReason reason,
                 std::string message) {
  Plan plan;
  plan.scenario = std::move(scenario_name);
  plan.modes = options.modes.name;
  plan.execution_model = options.execution_model;
  plan.status = PlanStatus::kBudgetExceeded;
  plan.reason = reason;
  plan.message = std::move(message);
  return plan;
}

int write_status_plan(const Plan& plan, const std::string& output) {
  std::fprintf(stderr, "corridor plan: %s\n", plan.message.c_str());
  if (!output.empty()) {
    if (Status written = write_plan(plan, output); !written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return written.error().code == ErrorCode::kInternal ? kExitInternal : kExitIo;
    }
    std::printf("wrote      %s\n", output.c_str());
  }
  return interrupted().load() ? kExitInterrupted : kExitBudget;
}

int run_plan(const PlanFlags& flags) {
  // --time-limit, Ctrl-C and --memory-limit bound the whole run: reading a city map, the set-up
  // and the search (core/stop.h); the search gets what the set-up left of the time.
  const StopCondition stop(&interrupted(), flags.time_limit_s, flags.memory_limit_mib << 20);
  auto modes = parse_mode_set(flags.modes);
  if (!modes) {
    std::fprintf(stderr, "corridor plan: --modes: %s\n", modes.error().message.c_str());
    return kExitBadInput;
  }
  if (Status s = refuse_overwriting_inputs(flags.output, {flags.scenario}, "-o"); !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitBadInput;
  }
  ScenarioLimits limits;
  limits.max_nodes = flags.max_nodes;
  limits.stop = &stop;
  auto scenario = load_scenario(flags.scenario, limits);
  if (!scenario && scenario.error().code == ErrorCode::kBudgetExceeded) {
    // Stopped while the city map was voxelized: the scenario's name is not known yet.
    PlannerOptions unread;
    unread.modes = *modes;
    return write_status_plan(
        status_plan(safe_file_name(std::filesystem::path(flags.scenario).stem().string()), unread,
                    budget_reason(stop.cause()), scenario.error().message + " (no search was run)"),
        flags.output);
  }
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return kExitBadInput;
  }
  PlannerOptions options;
  options.modes = *modes;
  options.execution_model = scenario->guidance.execution_model;
  if (!flags.execution_model.empty()) {
    const auto kind = parse_execution_model(flags.execution_model);
    if (!kind) {
      std::fprintf(stderr, "corridor plan: --execution-model: expected paper or joint, got '%s'\n",
                   flags.execution_model.c_str());
      return kExitBadInput;
    }
    options.execution_model = *kind;
  }
  options.max_expansions = flags.max_expansions;
  options.time_limit_s = flags.time_limit_s;
  options.suboptimality = flags.suboptimality;
  options.smooth = !flags.no_smooth;
  apply_search_flags(flags.search, options);
  options.cancel = &interrupted();

  // --memory-limit bounds the whole run: the maps the session builds (estimated per node, see
  // kApproxSessionBytesPerNode) are charged first, the search measures what it adds.
  if (flags.memory_limit_mib > 0) {
    const std::uint64_t limit = flags.memory_limit_mib << 20;
    const std::uint64_t maps =
        std::uint64_t(scenario->lattice.node_count()) * kApproxSessionBytesPerNode;
    if (maps >= limit) {
      return write_status_plan(
          status_plan(scenario->name, options, PlanReason::kMemoryLimit,
                      "memory limit of " + std::to_string(flags.memory_limit_mib) +
                          " MiB reached before the search: the map's " +
                          std::to_string(scenario->lattice.node_count()) + " nodes need about " +
                          format_bytes(double(maps)) +
                          " for the map, availability maps, distance field and cost-to-go (~" +
                          std::to_string(kApproxSessionBytesPerNode) + " bytes per node)"),
          flags.output);
    }
    options.memory_limit_bytes = limit - maps;
  }

  const std::string scenario_name = scenario->name;
  std::optional<PlanningSession> built;
  try {
    SessionOptions session_options;
    session_options.threads = flags.threads;
    session_options.stop = &stop;
    built.emplace(std::move(*scenario), session_options);
  } catch (const std::bad_alloc&) {
    return write_status_plan(
        status_plan(scenario_name, options, PlanReason::kOutOfMemory,
                    "out of memory during the set-up (map, availability maps, distance field or "
                    "cost-to-go), before any --memory-limit was reached; no search was run (try "
                    "--memory-limit below the memory available, or a coarser map)"),
        flags.output);
  }
  const PlanningSession& session = *built;
  if (!session.setup_status()) {
    return write_status_plan(session.plan(options), flags.output);
  }
  if (flags.time_limit_s > 0.0) options.time_limit_s = std::max(stop.remaining_s(), 1e-3);
  // An occupied start or goal: the planner reports no path; say where it is written.
  if (Status endpoints = check_endpoints(session.scenario(), session.map()); !endpoints) {
    std::fprintf(stderr, "%s\n", endpoints.error().message.c_str());
  }
  Plan plan;
  try {
    // A search longer than a second shows its expansions on a terminal (the line is cleared when
    // `display` ends, before the summary is printed).
    TerminalProgress display("corridor plan", flags.quiet, 1.0);
    options.progress = display.callback();
    plan = flags.contingency
               ? plan_with_contingency(session, options, {flags.contingency_tolerance})
               : session.plan(options);
  } catch (const std::bad_alloc&) {
    // The machine (or ulimit -v) ran out before --memory-limit did: still a budget, and still a
    // plan file that says so, without the path (the search's state is gone).
    plan = status_plan(session.scenario().name, options, PlanReason::kOutOfMemory,
                       "out of memory during the search, before any --memory-limit was reached "
                       "(set --memory-limit below the memory available to get the path to the "
                       "closest state)");
  }
  // The search was given what the set-up left of --time-limit: name the whole.
  if (const std::string search_limit = budget_words(PlanReason::kTimeLimit, options);
      flags.time_limit_s > 0.0 && plan.reason == PlanReason::kTimeLimit &&
      plan.message.rfind(search_limit, 0) == 0) {
    plan.message = "time limit of " + format_seconds(flags.time_limit_s) + " s reached (" +
                   format_seconds(session.setup_ms() / 1000.0) + " s of set-up, the rest for " +
                   "the search)" + plan.message.substr(search_limit.size());
  }
  // The search states the limit it was given, the part left after the maps: name both. Its
  // message starts with budget_words (planner.h), so the rest is cut after them.
  if (const std::string search_limit = budget_words(PlanReason::kMemoryLimit, options);
      flags.memory_limit_mib > 0 && plan.reason == PlanReason::kMemoryLimit) {
    plan.message =
        "memory limit of " + std::to_string(flags.memory_limit_mib) + " MiB reached (~" +
        std::to_string(((flags.memory_limit_mib << 20) - options.memory_limit_bytes) >> 20) +
        " MiB of maps, the rest for the search)" + plan.message.substr(search_limit.size());
  }
  print_plan_summary(plan, stdout);
  if (plan.contingency) {
    std::printf(
        "contingency %.1f %% of the smoothed nodes keep a safe INS-only landing (best of "
        "%zu plan(s) within %.0f %% of the cheapest)\n",
        100.0 * plan.contingency->fallback_share, plan.contingency->candidates,
        100.0 * plan.contingency->tolerance);
  }
  if (!flags.output.empty()) {
    if (Status written = write_plan(plan, flags.output, {.record_time = flags.record_time});
        !written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return written.error().code == ErrorCode::kInternal ? kExitInternal : kExitIo;
    }
    std::printf("wrote      %s\n", flags.output.c_str());
  }
  if (plan.status == PlanStatus::kBudgetExceeded) {
    std::fprintf(stderr, "corridor plan: %s\n", plan.message.c_str());
  }
  switch (plan.status) {
    case PlanStatus::kFound:
      return kExitOk;
    case PlanStatus::kNoPath:
      return kExitNoPath;
    case PlanStatus::kBudgetExceeded:
      return plan.reason == PlanReason::kInterrupted ? kExitInterrupted : kExitBudget;
  }
  return kExitInternal;
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto flags = std::make_shared<PlanFlags>();
  auto* cmd =
      app.add_subcommand("plan",
                         "Plan a path with its navigation and guidance modes and print a summary; "
                         "exit 0 found, 2 no path, 3 budget exceeded.");
  cmd->add_option("scenario", flags->scenario, "Scenario file (YAML, see docs/formats.md)")
      ->required();
  cmd->add_option("--modes", flags->modes,
                  "Mode set: TEST1 (ins,gps; waypoint), TEST2 (+optical_flow), TEST3 (TEST1 + "
                  "wall_following), TEST4 (all), or nav=ins,gps;guid=waypoint")
      ->capture_default_str();
  cmd->add_option("--execution-model", flags->execution_model,
                  "How the flown-path covariance E is propagated: joint (exact closed loop) or "
                  "paper (the paper's equations 12 and 19); default: the scenario's");
  cmd->add_option("-o,--output", flags->output, "Write the plan (corridor-plan/1 JSON) here");
  cmd->add_option("--max-expansions", flags->max_expansions,
                  "Stop after this many expansions with budget_exceeded (0: no limit)")
      ->check(integer_in(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--suboptimality", flags->suboptimality,
                  "Weighted A*: the plan costs at most this factor times the exact search's "
                  "(1: exact)")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s,
                  "Stop after this many seconds with budget_exceeded, the set-up (city map, "
                  "availability maps, distance field, cost-to-go) included (0: no limit)")
      ->check(number_in(0.0, kMaxSeconds))
      ->capture_default_str();
  cmd->add_option("--memory-limit", flags->memory_limit_mib,
                  "Stop when the maps (estimated at ~" +
                      std::to_string(kApproxSessionBytesPerNode) +
                      " bytes per node; during the set-up: the resident memory) and the search "
                      "hold more than this many MiB, with budget_exceeded (0: no limit)")
      ->check(integer_in(0, kMaxMemoryMib))
      ->capture_default_str();
  add_search_flags(*cmd, flags->search);
  cmd->add_flag("--no-smooth", flags->no_smooth, "Skip the Theta*-like smoothing");
  cmd->add_flag("--contingency", flags->contingency,
                "Prefer, among plans within --contingency-tolerance of the cheapest, the one whose "
                "nodes keep a safe INS-only landing if GPS is lost there; print and record the "
                "share (docs/replanning.md)");
  cmd->add_option("--contingency-tolerance", flags->contingency_tolerance,
                  "Relative extra cost a contingency plan may have")
      ->check(number_in(0.0, 10.0))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", flags->quiet,
                "No progress line on stderr (shown only on a terminal, for searches over 1 s)");
  cmd->add_flag("--record-time", flags->record_time,
                "Write the planning time into the plan file (stats.time_ms; otherwise 0, so that "
                "the same input writes the same bytes)");
  cmd->add_option("--threads", flags->threads,
                  "Threads for the availability maps (identical maps for any count; default: the "
                  "cores, at most 8)")
      ->check(integer_in(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-nodes", flags->max_nodes,
                  "Refuse maps with more nodes than this (default: what half this machine's "
                  "memory holds)")
      ->check(integer_in(1, kMaxNodesLimit))
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_plan(*flags); });
}

}  // namespace corridor::app
