// `corridor bench SCENARIO...`: the paper's experiment over a suite of scenarios; with
// --timing, the planner's speed against the plain A* instead (report/timing.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "commands.h"
#include "corridor/core/files.h"
#include "corridor/report/benchmark.h"
#include "corridor/report/benchmark_report.h"
#include "corridor/report/timing.h"
#include "flags.h"
#include "progress_display.h"

namespace corridor::app {
namespace {

struct BenchFlags {
  std::vector<std::string> scenarios;
  std::vector<std::string> modes = {"TEST1", "TEST2", "TEST3", "TEST4"};
  std::vector<std::string> models = {"paper", "joint"};
  std::string output = "results";
  bool report = false;
  bool record_time = false;
  std::size_t simulate_runs = 0;
  int jobs = 1;
  std::uint64_t max_expansions = 0;
  double time_limit_s = 0.0;
  double suboptimality = 1.0;
  std::uint64_t memory_limit_mib = 0;
  bool timing = false;
  bool quiet = false;
  int repeat = 5;
  std::size_t max_nodes = default_max_nodes();
  SearchFlags search;
  std::vector<std::string> compare_pareto;  // scenario files, or "all"
};

Status write_text(const std::filesystem::path& path, const std::string& text) {
  return write_file_atomically(path.string(), text);
}

// The exit code of a failed bench: what the error says went wrong.
int exit_code_of(const Error& error) {
  switch (error.code) {
    case ErrorCode::kIo:
      return kExitIo;
    case ErrorCode::kBudgetExceeded:
      return kExitBudget;
    case ErrorCode::kInternal:
      return kExitInternal;
    default:
      return kExitBadInput;
  }
}

// The mode sets and execution models of the flags; false (after a message) on a bad one.
bool parse_runs(const BenchFlags& flags, std::vector<ModeSet>& mode_sets,
                std::vector<ExecutionModelKind>& models) {
  for (const std::string& text : flags.modes) {
    auto set = parse_mode_set(text);
    if (!set) {
      std::fprintf(stderr, "corridor bench: --modes: %s\n", set.error().message.c_str());
      return false;
    }
    mode_sets.push_back(*set);
  }
  for (const std::string& text : flags.models) {
    const auto model = parse_execution_model(text);
    if (!model) {
      std::fprintf(stderr, "corridor bench: --execution-model: expected paper or joint, got '%s'\n",
                   text.c_str());
      return false;
    }
    models.push_back(*model);
  }
  return true;
}

void set_budgets(const BenchFlags& flags, PlannerOptions& planner) {
  planner.max_expansions = flags.max_expansions;
  planner.time_limit_s = flags.time_limit_s;
  planner.suboptimality = flags.suboptimality;
  planner.memory_limit_bytes = flags.memory_limit_mib << 20;
  planner.cancel = &interrupted();
  apply_search_flags(flags.search, planner);
}

int run_timing_bench(const BenchFlags& flags) {
  TimingOptions options;
  options.scenarios = flags.scenarios;
  if (!parse_runs(flags, options.mode_sets, options.execution_models)) return kExitBadInput;
  if (flags.jobs > 1) {
    // Runs planned at once share the cores and the caches, which is what a timing must exclude.
    std::fprintf(stderr, "corridor bench: --timing plans one run at a time; --jobs %d ignored\n",
                 flags.jobs);
  }
  options.repeat = flags.repeat;
  options.max_nodes = flags.max_nodes;
  set_budgets(flags, options.planner);
  options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };

  const std::filesystem::path out(flags.output);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create: %s\n", out.string().c_str(), ec.message().c_str());
    return kExitIo;
  }
  auto result = run_timing(options);
  if (!result) {
    std::fprintf(stderr, "%s\n", result.error().message.c_str());
    return exit_code_of(result.error());
  }
  const std::string table = timing_table(*result);
  std::printf("%s", table.c_str());
  for (const auto& [name, text] :
       {std::pair{"timing.json", timing_json(*result)}, std::pair{"timing.md", table}}) {
    if (Status s = write_text(out / name, text); !s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return kExitIo;
    }
  }
  std::printf("\nwrote %s and %s\n", (out / "timing.json").string().c_str(),
              (out / "timing.md").string().c_str());
  if (result->interrupted) return kExitInterrupted;
  const bool budget = std::any_of(result->rows.begin(), result->rows.end(), [](const auto& row) {
    return row.status == PlanStatus::kBudgetExceeded;
  });
  return budget ? kExitBudget : kExitOk;
}

int run_bench(const BenchFlags& flags) {
  if (flags.timing) return run_timing_bench(flags);
  BenchmarkOptions options;
  options.scenarios = flags.scenarios;
  if (!parse_runs(flags, options.mode_sets, options.execution_models)) return kExitBadInput;
  options.output_dir = flags.output;
  options.jobs = flags.jobs;
  options.record_time = flags.record_time;
  options.simulate_runs = flags.simulate_runs;
  options.max_nodes = flags.max_nodes;
  options.compare_pareto = flags.compare_pareto;
  if (std::find(flags.compare_pareto.begin(), flags.compare_pareto.end(), "all") !=
      flags.compare_pareto.end()) {
    options.compare_pareto = flags.scenarios;
  }
  set_budgets(flags, options.planner);
  // Runs done, expansions and time left on a terminal; the per-run lines print around it.
  TerminalProgress display("corridor bench", flags.quiet);
  options.on_progress = display.callback();
  options.progress = [&display](const std::string& line) { display.print_line(line); };

  const std::filesystem::path out(flags.output);
  ScenarioDone figures;
  if (flags.report) {
    figures = [&](const PlanningSession& session, std::span<const BenchmarkRow> rows) {
      display.print_line("figures for " +
                         (rows.empty() ? std::string("?") : rows.front().scenario));
      return write_scenario_figures(session, rows, (out / "figures").string());
    };
  }
  auto result = run_benchmark(options, figures);
  display.clear();
  if (!result) {
    std::fprintf(stderr, "%s\n", result.error().message.c_str());
    return exit_code_of(result.error());
  }
  const std::string table = benchmark_table(*result);
  std::printf("%s", table.c_str());
  if (Status s = write_text(out / "bench.md", table); !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitIo;
  }
  if (flags.report) {
    if (Status s = write_text(out / "report.md", benchmark_report(*result)); !s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      return kExitIo;
    }
    std::printf("\nwrote %s\n", (out / "report.md").string().c_str());
  }
  if (interrupted().load()) return kExitInterrupted;
  // A run that hit --time-limit, --max-expansions or --memory-limit: its plan file says so, and
  // so does the exit code.
  const bool budget = std::any_of(result->rows.begin(), result->rows.end(), [](const auto& row) {
    return row.plan.status == PlanStatus::kBudgetExceeded ||
           (row.pareto && row.pareto->status == PlanStatus::kBudgetExceeded);
  });
  if (budget) {
    std::fprintf(stderr,
                 "corridor bench: at least one run stopped at a budget (budget_exceeded)\n");
  }
  // --simulate under the run's --time-limit or --memory-limit: a cut Monte Carlo is a budget too.
  const auto cut = std::find_if(result->rows.begin(), result->rows.end(), [](const auto& row) {
    return row.simulation && row.simulation->stop != SimulationStop::kNone;
  });
  if (cut != result->rows.end()) {
    std::fprintf(stderr, "corridor bench: the simulation of %s %s stopped: %s\n",
                 cut->scenario.c_str(), cut->modes.c_str(), cut->simulation->stop_message.c_str());
  }
  return budget || cut != result->rows.end() ? kExitBudget : kExitOk;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  auto* cmd = app.add_subcommand(
      "bench",
      "Plan every scenario with every mode set and execution model (the paper's "
      "experiment); write the plan files, a table and, with --report, the report.");
  cmd->add_option("scenarios", flags->scenarios, "Scenario files (YAML)")->required();
  cmd->add_option("--modes", flags->modes, "Mode sets, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--execution-model", flags->models, "Execution models, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("-o,--output", flags->output,
                  "Folder for plans/, bench.md and (with --report) report.md and figures/; with "
                  "--timing, timing.json and timing.md")
      ->capture_default_str();
  auto* report =
      cmd->add_flag("--report", flags->report, "Also write report.md with figures (PNG)");
  cmd->add_flag("-q,--quiet", flags->quiet,
                "No progress line on stderr (shown only on a terminal)");
  cmd->add_flag("--record-time", flags->record_time,
                "Write planning times into the plan files (the tables always show them)");
  cmd->add_option("--jobs", flags->jobs,
                  "Runs planned at once (plans are identical for any value; timings share cores)")
      ->check(integer_in(1, 64))
      ->capture_default_str();
  auto* simulate =
      cmd->add_option("--simulate", flags->simulate_runs,
                      "Fly every found plan and the uncertainty-blind baseline in this many Monte "
                      "Carlo runs; the collision rates go into the report (0: none)")
          ->check(integer_in(0, kMaxRuns))
          ->capture_default_str();
  cmd->add_option("--max-expansions", flags->max_expansions, "Per run, 0: no limit")
      ->check(integer_in(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  add_search_flags(*cmd, flags->search);
  auto* compare =
      cmd->add_option("--compare-pareto", flags->compare_pareto,
                      "Also plan these scenarios' runs (files as given, comma-separated, or 'all') "
                      "with the Pareto search; the report puts both searches side by side")
          ->delimiter(',');
  cmd->add_option("--suboptimality", flags->suboptimality,
                  "Weighted A*: the plan costs at most this factor times the exact search's "
                  "(1: exact)")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s, "Seconds per run, 0: no limit")
      ->check(number_in(0.0, kMaxSeconds))
      ->capture_default_str();
  cmd->add_option("--memory-limit", flags->memory_limit_mib,
                  "Per run: stop when the search holds more than this many MiB (0: no limit)")
      ->check(integer_in(0, kMaxMemoryMib))
      ->capture_default_str();
  cmd->add_option("--max-nodes", flags->max_nodes, "Refuse maps with more nodes than this")
      ->check(integer_in(1, kMaxNodesLimit))
      ->capture_default_str();
  auto* timing = cmd->add_flag(
      "--timing", flags->timing,
      "Instead of the plans: time every run --repeat times, one at a time on one thread, with "
      "the plain A* on the same lattice; write timing.json (corridor-timing/1) and timing.md");
  timing->excludes(report)->excludes(simulate)->excludes(compare);
  cmd->add_option("--repeat", flags->repeat, "With --timing: plans per run (medians and minima)")
      ->check(integer_in(1, 1000))
      ->needs(timing)
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_bench(*flags); });
}

}  // namespace corridor::app
