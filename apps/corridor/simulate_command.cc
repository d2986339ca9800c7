// `corridor simulate PLAN --scenario FILE`: Monte Carlo flight of a plan, consistency of the
// predicted covariances and collision rates against an uncertainty-blind shortest path.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <thread>

#include "commands.h"
#include "corridor/core/files.h"
#include "corridor/core/stop.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/report/simulation_figure.h"
#include "corridor/simulation/event_flight.h"
#include "corridor/simulation/simulation_report.h"
#include "flags.h"
#include "progress_display.h"

namespace corridor::app {
namespace {

struct SimulateFlags {
  std::string plan;
  std::string scenario;
  std::size_t runs = 1000;
  std::uint64_t seed = 1;
  std::string output;
  int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, 2);
  std::size_t trajectories = 30;
  std::size_t json_trajectories = 0;
  bool no_baseline = false;
  bool no_feedforward = false;
  bool exact_truth = false;
  bool quiet = false;
  std::string filter = "nominal";
  std::size_t max_nodes = default_max_nodes();
  double time_limit_s = 0.0;  // 0: no limit
  std::string events;         // --events FILE: fly blind and replanning (docs/replanning.md)
  std::uint64_t memory_limit_mib = default_memory_limit_mib();  // 0: no limit
};

// How many nodes of a flight fall outside the consistent range, per statistic.
struct OutsideCounts {
  int joint = 0, paper = 0, localization = 0, defined = 0;
};

OutsideCounts count_outside(const FlightReport& f, const ConsistencyExpectations& x) {
  OutsideCounts c;
  for (std::size_t k = 1; k < f.nodes.size(); ++k) {
    const NodeConsistency& n = f.nodes[k];
    if (!n.joint.defined) continue;
    ++c.defined;
    c.joint += x.nees_mean.contains(n.joint.nees_mean) ? 0 : 1;
    c.paper += n.paper.defined && x.nees_mean.contains(n.paper.nees_mean) ? 0 : 1;
    c.localization += x.nees_mean.contains(n.localization.nees_mean) ? 0 : 1;
  }
  return c;
}

void print_flight(const FlightReport& f, const ConsistencyExpectations& x, std::size_t runs) {
  std::printf(
      "%-9s %6.1f m, %5.1f s (%.1f s INS-only), %zu nodes: %zu of %zu runs touched an "
      "obstacle, %.2f %% [%.2f, %.2f] %%\n",
      f.name.c_str(), f.length_m, f.duration_s, f.ins_only_s, f.nodes.size(), f.collisions, runs,
      100.0 * f.collision_rate, 100.0 * f.collision_ci.low, 100.0 * f.collision_ci.high);
  const OutsideCounts c = count_outside(f, x);
  double worst_joint = 0.0, worst_paper = 0.0, worst_localization = 0.0;
  for (const NodeConsistency& n : f.nodes) {
    worst_joint = std::max(worst_joint, n.joint.nees_mean);
    worst_paper = std::max(worst_paper, n.paper.nees_mean);
    worst_localization = std::max(worst_localization, n.localization.nees_mean);
  }
  std::printf(
      "          mean NEES outside [%.2f, %.2f] at %d (joint), %d (paper), %d "
      "(localization) of %d nodes; largest %.2f, %.2f, %.2f\n",
      x.nees_mean.low, x.nees_mean.high, c.joint, c.paper, c.localization, c.defined, worst_joint,
      worst_paper, worst_localization);
}

// A simulation that did not fly: its message and the exit code of its cause.
int refused(const Error& error) {
  std::fprintf(stderr, "corridor simulate: %s\n", error.message.c_str());
  if (interrupted().load()) return kExitInterrupted;
  if (error.code == ErrorCode::kBudgetExceeded) return kExitBudget;
  return error.code == ErrorCode::kInternal ? kExitInternal : kExitBadInput;
}

// --events: the plan flown blind to the events and with replanning (docs/replanning.md).
int run_with_events(const SimulateFlags& flags, const PlanningSession& session, const Plan& plan,
                    const SimulationOptions& options) {
  auto events = read_event_file(flags.events);
  if (!events) {
    std::fprintf(stderr, "%s\n", events.error().message.c_str());
    return kExitBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  Result<EventFlightReport> report = fly_with_events(session, plan, *events, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!report) return refused(report.error());
  std::printf(
      "simulated  %s with %zu event(s) of %s (%zu after the goal, ignored), %zu runs, "
      "seed %llu, %.2f s\n",
      flags.plan.c_str(), report->events.size(), flags.events.c_str(), report->ignored_events,
      report->blind.runs, static_cast<unsigned long long>(options.seed), seconds);
  for (const ReplanStep& step : report->replans) {
    std::printf("replan     at node %zu (t = %.1f s), %zu observation(s): %s, %.1f ms\n",
                step.at_node, step.t_s, step.observations, step.outcome.c_str(), step.time_ms);
  }
  for (const FlownMission* m : {&report->blind, &report->replanned}) {
    std::printf(
        "%-10s %6.1f m, %5.1f s (%.1f s INS-only), cost %.6g m^3: %zu of %zu runs "
        "touched an obstacle, %.2f %% [%.2f, %.2f] %%\n",
        m->name.c_str(), m->flight.length_m(), m->flight.duration_s(), m->flight.ins_only_time_s(),
        m->cost_m3, m->collisions, m->runs, 100.0 * m->collision_rate, 100.0 * m->collision_ci.low,
        100.0 * m->collision_ci.high);
  }
  if (!flags.output.empty()) {
    const std::string path =
        flags.output.size() > 5 && flags.output.compare(flags.output.size() - 5, 5, ".json") == 0
            ? flags.output
            : flags.output + ".json";
    if (Status s = write_file_atomically(path, event_flight_report_json(*report)); !s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return kExitIo;
    }
    std::printf("wrote      %s\n", path.c_str());
  }
  return kExitOk;
}

int run_simulate(const SimulateFlags& flags) {
  if (!flags.output.empty() && flags.events.empty()) {
    const ReportFiles outputs = report_files(flags.output);
    for (const std::string& output : {outputs.json, outputs.markdown, outputs.figure}) {
      if (Status s = refuse_overwriting_inputs(output, {flags.plan, flags.scenario}, "-o"); !s) {
        std::fprintf(stderr, "%s\n", s.error().message.c_str());
        return kExitBadInput;
      }
    }
  }
  auto plan = read_plan(flags.plan);
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.error().message.c_str());
    return kExitBadInput;
  }
  if (!flags.events.empty()) {
    if (Status s = refuse_overwriting_inputs(flags.output,
                                             {flags.plan, flags.scenario, flags.events}, "-o");
        !s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return kExitBadInput;
    }
    if (auto events = read_event_file(flags.events); !events) {
      std::fprintf(stderr, "%s\n", events.error().message.c_str());
      return kExitBadInput;
    }
  }
  auto scenario = load_scenario(flags.scenario, {flags.max_nodes});
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return kExitBadInput;
  }
  if (plan->scenario != scenario->name) {
    std::fprintf(
        stderr, "corridor simulate: %s was planned for scenario '%s', but %s is scenario '%s'\n",
        flags.plan.c_str(), plan->scenario.c_str(), flags.scenario.c_str(), scenario->name.c_str());
    return kExitBadInput;
  }
  SimulatePlanOptions options;
  options.simulation.runs = flags.runs;
  options.simulation.seed = flags.seed;
  options.simulation.threads = flags.threads;
  options.simulation.sample_trajectories = flags.trajectories;
  options.simulation.corner_feedforward = !flags.no_feedforward;
  options.simulation.exact_truth = flags.exact_truth;
  options.simulation.filter_linearization =
      flags.filter == "ekf" ? FilterLinearization::kEstimate : FilterLinearization::kNominal;
  options.simulation.cancel = &interrupted();
  options.simulation.time_limit_s = flags.time_limit_s;
  options.simulation.keep_partial = true;
  options.baseline = !flags.no_baseline;
  options.json_trajectories = flags.json_trajectories;

  // --memory-limit bounds the maps the session builds (estimated per node) and the run records
  // of both flights (the runs are capped at what fits before any is flown).
  const std::uint64_t maps_bytes =
      std::uint64_t(scenario->lattice.node_count()) * kApproxSessionBytesPerNode;
  if (flags.memory_limit_mib > 0) {
    const std::uint64_t limit = flags.memory_limit_mib << 20;
    const std::uint64_t maps = maps_bytes;
    if (maps >= limit) {
      std::fprintf(stderr,
                   "corridor simulate: memory limit of %llu MiB reached before the first run: the "
                   "map's %zu nodes need about %s (~%zu bytes per node)\n",
                   static_cast<unsigned long long>(flags.memory_limit_mib),
                   scenario->lattice.node_count(), format_bytes(double(maps)).c_str(),
                   kApproxSessionBytesPerNode);
      return kExitBudget;
    }
    options.simulation.memory_limit_bytes = limit - maps;
  }

  // Ctrl-C and --memory-limit bound the set-up too (core/stop.h); --time-limit counts from the
  // first run (docs/cli.md).
  const StopCondition stop(&interrupted(), 0.0, flags.memory_limit_mib << 20);
  SessionOptions session_options;
  session_options.threads = flags.threads;
  session_options.stop = &stop;
  const PlanningSession session(std::move(*scenario), session_options);
  if (const Status& setup = session.setup_status(); !setup) {
    std::fprintf(stderr, "corridor simulate: %s (set-up; no run was flown)\n",
                 setup.error().message.c_str());
    return interrupted().load() ? kExitInterrupted : kExitBudget;
  }
  if (Status endpoints = check_endpoints(session.scenario(), session.map()); !endpoints) {
    std::fprintf(stderr, "%s\n", endpoints.error().message.c_str());
    return kExitBadInput;
  }
  if (!flags.events.empty()) return run_with_events(flags, session, *plan, options.simulation);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Result<SimulationReport>> flown;
  {
    TerminalProgress display("corridor simulate", flags.quiet);
    options.simulation.progress = display.callback();
    flown.emplace(simulate_plan(session, *plan, options));
  }
  Result<SimulationReport>& report = *flown;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!report) return refused(report.error());
  std::printf("simulated  %s (%s, %s model), %zu runs, seed %llu, %d threads, %.2f s\n",
              flags.plan.c_str(), report->plan_modes.c_str(), report->plan_execution_model.c_str(),
              report->runs, static_cast<unsigned long long>(report->seed), flags.threads, seconds);
  print_flight(report->plan, report->expectations, report->runs);
  if (report->baseline) {
    print_flight(*report->baseline, report->expectations, report->runs);
  } else if (options.baseline) {
    std::printf("baseline   none: %s\n", report->baseline_problem.c_str());
  }
  if (!flags.output.empty()) {
    Result<ReportFiles> files = write_simulation_report(session, *report, flags.output);
    if (!files) {
      std::fprintf(stderr, "%s\n", files.error().message.c_str());
      return kExitIo;
    }
    std::printf("wrote      %s, %s, %s\n", files->json.c_str(), files->markdown.c_str(),
                files->figure.c_str());
  }
  if (report->stop != SimulationStop::kNone) {
    const std::string share =
        report->stop == SimulationStop::kMemoryLimit
            ? " (what --memory-limit " + std::to_string(flags.memory_limit_mib) +
                  " MiB leaves after ~" + format_bytes(double(maps_bytes)) + " for the maps)"
            : std::string();
    std::fprintf(stderr,
                 "corridor simulate: %s%s; the report holds the statistics of the runs "
                 "completed\n",
                 report->stop_message.c_str(), share.c_str());
    return report->stop == SimulationStop::kCancelled ? kExitInterrupted : kExitBudget;
  }
  return kExitOk;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto flags = std::make_shared<SimulateFlags>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Fly a plan in a Monte Carlo simulation of the closed loop (true motion, sensors, "
      "navigation filter, guidance law); report the consistency of the predicted covariances P "
      "and E (paper and joint models) and the collision rate, against the shortest path that "
      "ignores uncertainty.");
  cmd->add_option("plan", flags->plan, "Plan file (corridor-plan/1 JSON)")->required();
  cmd->add_option("--scenario", flags->scenario,
                  "The scenario file the plan was made for (its name must match the plan's)")
      ->required();
  cmd->add_option("--runs", flags->runs, "Monte Carlo runs")
      ->check(integer_in(2, kMaxRuns))
      ->capture_default_str();
  cmd->add_option("--seed", flags->seed, "Seed; run r draws from splitmix64(splitmix64(seed) + r)")
      ->check(integer_in(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("-o,--output", flags->output,
                  "Write REPORT.json (corridor-sim/1), REPORT.md and REPORT.png (a trailing "
                  ".json is dropped)");
  cmd->add_option("--threads", flags->threads, "Threads (results are identical for any count)")
      ->check(integer_in(1, 256))
      ->capture_default_str();
  cmd->add_option("--trajectories", flags->trajectories,
                  "True paths of the first this many runs drawn in the figure")
      ->check(integer_in(0, 10000))
      ->capture_default_str();
  cmd->add_option("--json-trajectories", flags->json_trajectories,
                  "Also write the true paths of the first this many runs (at most --trajectories) "
                  "into REPORT.json, to the millimetre, for `corridor view --simulation`")
      ->check(CLI::Range(std::size_t(0), std::size_t(1000)))
      ->capture_default_str();
  cmd->add_option("--filter", flags->filter,
                  "The vehicle's filter: nominal (linearized on the plan's reference, the filter "
                  "the plan's P describes) or ekf (linearized at its estimate)")
      ->check(CLI::IsMember({"nominal", "ekf"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", flags->quiet,
                "No progress line on stderr (shown only on a terminal)");
  cmd->add_flag("--no-baseline", flags->no_baseline, "Skip the uncertainty-blind shortest path");
  cmd->add_flag("--no-feedforward", flags->no_feedforward,
                "Do not feed the nominal turn forward at the nodes (turns become transients)");
  cmd->add_flag("--exact-truth", flags->exact_truth,
                "Integrate the true motion exactly (zero-order hold) instead of by Euler steps");
  cmd->add_option("--events", flags->events,
                  "Event file (corridor-events/1, docs/replanning.md): fly the plan blind to the "
                  "events and replanning when they happen; -o then writes one JSON report "
                  "(corridor-events-sim/1)");
  cmd->add_option("--max-nodes", flags->max_nodes,
                  "Refuse maps with more nodes than this (default: what half this machine's "
                  "memory holds)")
      ->check(integer_in(1, kMaxNodesLimit))
      ->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s,
                  "Start no run after this many seconds; the report covers the runs completed, "
                  "exit 3 (0: no limit)")
      ->check(number_in(0.0, kMaxSeconds))
      ->capture_default_str();
  cmd->add_option("--memory-limit", flags->memory_limit_mib,
                  "MiB for the maps (estimated) and the run records; fewer runs fly when they "
                  "do not fit, exit 3 (default: half this machine's memory; 0: no limit)")
      ->check(integer_in(0, kMaxMemoryMib))
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_simulate(*flags); });
}

}  // namespace corridor::app
