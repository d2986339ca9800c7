// `corridor bench SCENARIO...`: the paper's experiment over a suite of scenarios.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "corridor/report/benchmark.h"
#include "corridor/report/benchmark_report.h"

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
  std::size_t max_nodes = default_max_nodes();
};

Status write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return make_error(ErrorCode::kIo, path.string() + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) return make_error(ErrorCode::kIo, path.string() + ": write failed");
  return Ok{};
}

int run_bench(const BenchFlags& flags) {
  BenchmarkOptions options;
  options.scenarios = flags.scenarios;
  for (const std::string& text : flags.modes) {
    auto set = parse_mode_set(text);
    if (!set) {
      std::fprintf(stderr, "corridor bench: --modes: %s\n", set.error().message.c_str());
      return kExitBadInput;
    }
    options.mode_sets.push_back(*set);
  }
  for (const std::string& text : flags.models) {
    const auto model = parse_execution_model(text);
    if (!model) {
      std::fprintf(stderr, "corridor bench: --execution-model: expected paper or joint, got '%s'\n",
                   text.c_str());
      return kExitBadInput;
    }
    options.execution_models.push_back(*model);
  }
  options.output_dir = flags.output;
  options.jobs = flags.jobs;
  options.record_time = flags.record_time;
  options.simulate_runs = flags.simulate_runs;
  options.max_nodes = flags.max_nodes;
  options.planner.max_expansions = flags.max_expansions;
  options.planner.time_limit_s = flags.time_limit_s;
  options.planner.cancel = &interrupted();
  options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };

  const std::filesystem::path out(flags.output);
  ScenarioDone figures;
  if (flags.report) {
    figures = [&](const PlanningSession& session, std::span<const BenchmarkRow> rows) {
      std::fprintf(stderr, "figures for %s\n", rows.empty() ? "?" : rows.front().scenario.c_str());
      return write_scenario_figures(session, rows, (out / "figures").string());
    };
  }
  auto result = run_benchmark(options, figures);
  if (!result) {
    std::fprintf(stderr, "%s\n", result.error().message.c_str());
    return result.error().code == ErrorCode::kIo ? kExitIo : kExitBadInput;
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
  return interrupted().load() ? kExitInterrupted : kExitOk;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  auto* cmd = app.add_subcommand(
      "bench", "Plan every scenario with every mode set and execution model (the paper's "
               "experiment); write the plan files, a table and, with --report, the report.");
  cmd->add_option("scenarios", flags->scenarios, "Scenario files (YAML)")->required();
  cmd->add_option("--modes", flags->modes, "Mode sets, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--execution-model", flags->models, "Execution models, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("-o,--output", flags->output,
                  "Folder for plans/, bench.md and (with --report) report.md and figures/")
      ->capture_default_str();
  cmd->add_flag("--report", flags->report, "Also write report.md with figures (PNG)");
  cmd->add_flag("--record-time", flags->record_time,
                "Write planning times into the plan files (the tables always show them)");
  cmd->add_option("--jobs", flags->jobs,
                  "Runs planned at once (plans are identical for any value; timings share cores)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--simulate", flags->simulate_runs,
                  "Fly every found plan and the uncertainty-blind baseline in this many Monte "
                  "Carlo runs; the collision rates go into the report (0: none)")
      ->capture_default_str();
  cmd->add_option("--max-expansions", flags->max_expansions, "Per run, 0: no limit")
      ->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s, "Seconds per run, 0: no limit")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--max-nodes", flags->max_nodes, "Refuse maps with more nodes than this")
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_bench(*flags); });
}

}  // namespace corridor::app
