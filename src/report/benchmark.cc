#include "corridor/report/benchmark.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

#include "corridor/core/files.h"
#include "corridor/core/text.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor {

ModeShares mode_shares(const PlanPath& path) {
  ModeShares shares;
  if (path.length_m <= 0.0) return shares;
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const PlanNode& node = path.nodes[n];
    const double share = (node.position - path.nodes[n - 1].position).norm() / path.length_m;
    if (node.navigation) shares.navigation[std::size_t(*node.navigation)] += share;
    if (node.guidance) shares.guidance[std::size_t(*node.guidance)] += share;
  }
  return shares;
}

PathExposure path_exposure(const PlanningSession& session, const PlanPath& path) {
  PathExposure exposure;
  const LatticeGeometry& g = session.map().geometry();
  if (path.nodes.size() < 2) return exposure;
  const int flight_level = path.nodes.front().index.k;
  const double spacing = 0.5 * g.resolution.minCoeff();
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const Vec3 a = path.nodes[n - 1].position, b = path.nodes[n].position;
    const int samples = std::max(1, int(std::ceil((b - a).norm() / spacing)));
    const double piece = (b - a).norm() / samples;
    for (int s = 0; s < samples; ++s) {
      const Vec3 p = a + ((s + 0.5) / samples) * (b - a);
      const auto node = g.nearest(p);
      if (node && node->k == flight_level &&
          !session.availability().available(g.id(*node), NavigationMode::kGps)) {
        exposure.gps_denied_at_flight_level_m += piece;
      }
      if (path.nodes[n].guidance == GuidanceMode::kWallFollowing) {
        exposure.wall_following_m += piece;
      }
    }
  }
  return exposure;
}

namespace {

// The scenario's name and the mode set come from files and flags: made safe as one path
// component, so that `name: ../../x` cannot write outside plans/ (issue 12).
std::string plan_file_name(const BenchmarkRow& row, std::string_view suffix = "") {
  return safe_file_name(row.scenario + "-" + row.modes + "-" +
                        std::string(to_string(row.execution_model)) + std::string(suffix)) +
         ".json";
}

bool same_file_name(const std::string& a, const std::string& b) {
  return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
}

bool compared_with_pareto(const BenchmarkOptions& options, const std::string& file) {
  return std::any_of(options.compare_pareto.begin(), options.compare_pareto.end(),
                     [&](const std::string& c) { return same_file_name(c, file); });
}

std::string fixed(double value, int decimals) { return fixed_decimals(value, decimals); }

std::string progress_line(std::size_t done, std::size_t total, const BenchmarkRow& row,
                          const Plan& plan) {
  return "[" + std::to_string(done) + "/" + std::to_string(total) + "] " + row.scenario + " " +
         row.modes + " " + std::string(to_string(row.execution_model)) +
         (plan.stats.search == "pareto" ? " pareto" : "") + ": " +
         std::string(to_string(plan.status)) + ", " + fixed(plan.smoothed.cost_m3, 0) + " m^3, " +
         fixed(plan.smoothed.length_m, 1) + " m, " + fixed(plan.stats.time_ms, 0) + " ms";
}

}  // namespace

Result<BenchmarkResult> run_benchmark(const BenchmarkOptions& options,
                                      const ScenarioDone& on_scenario) {
  BenchmarkResult result;
  // Refused before anything is written.
  for (const std::string& file : options.compare_pareto) {
    if (std::none_of(options.scenarios.begin(), options.scenarios.end(),
                     [&](const std::string& s) { return same_file_name(s, file); })) {
      return make_error(ErrorCode::kInvalidInput,
                        "--compare-pareto: '" + file +
                            "' is not one of the scenarios benchmarked (give the same file)");
    }
  }
  if (!options.compare_pareto.empty() && options.planner.search != SearchKind::kSingle) {
    return make_error(ErrorCode::kInvalidInput,
                      "--compare-pareto: the runs themselves must use the single-label search "
                      "(drop --search pareto)");
  }
  const std::filesystem::path plans_dir = std::filesystem::path(options.output_dir) / "plans";
  if (!options.output_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(plans_dir, ec);
    if (ec)
      return make_error(ErrorCode::kIo, plans_dir.string() + ": cannot create: " + ec.message());
  }
  const std::size_t runs_per_scenario = options.mode_sets.size() * options.execution_models.size();
  std::size_t total = runs_per_scenario * options.scenarios.size();
  for (const std::string& file : options.scenarios) {
    if (compared_with_pareto(options, file)) total += runs_per_scenario;
  }
  std::size_t done = 0;
  std::mutex progress_mutex;
  ProgressReporter reporter(options.on_progress);
  std::atomic<std::uint64_t> expansions{0};
  std::atomic<std::uint64_t> runs_done{0};

  // Plan and figure files are named after the scenario: two scenarios with the same (made-safe)
  // name would overwrite each other's files.
  std::map<std::string, std::string> file_of_name;
  for (const std::string& file : options.scenarios) {
    // Interrupted: no further scenario is set up (its runs would not start anyway).
    if (options.planner.cancel != nullptr && options.planner.cancel->load()) break;
    // Ctrl-C during a scenario's set-up ends it within the stages' polling interval
    // (core/stop.h); its runs then never start, like those of the scenarios after it.
    const StopCondition stop(options.planner.cancel, 0.0);
    ScenarioLimits limits;
    limits.max_nodes = options.max_nodes;
    limits.stop = &stop;
    auto scenario = load_scenario(file, limits);
    if (!scenario && stop.stopped()) break;
    if (!scenario) return scenario.error();
    const auto [seen, fresh] = file_of_name.emplace(safe_file_name(scenario->name), file);
    if (!fresh) {
      return make_error(ErrorCode::kInvalidInput,
                        file + ": key 'name': '" + scenario->name + "' names the files as " +
                            seen->second +
                            "'s scenario does; their plans would overwrite each other (give "
                            "each scenario its own name)");
    }
    const bool with_pareto = compared_with_pareto(options, file);
    SessionOptions session_options;
    session_options.stop = &stop;
    const PlanningSession session(std::move(*scenario), session_options);
    if (!session.setup_status()) break;
    std::vector<BenchmarkRow> rows;
    std::vector<PlannerOptions> runs;
    for (ExecutionModelKind model : options.execution_models) {
      for (const ModeSet& modes : options.mode_sets) {
        BenchmarkRow row;
        row.scenario = session.scenario().name;
        row.scenario_file = file;
        row.description = session.scenario().description;
        row.modes = modes.name;
        row.execution_model = model;
        row.setup_ms = session.setup_ms();
        rows.push_back(std::move(row));
        PlannerOptions run = options.planner;
        run.modes = modes;
        run.execution_model = model;
        runs.push_back(run);
      }
    }
    // Each run writes only its own row, so the rows never depend on the thread count.
    std::vector<std::optional<Error>> errors(rows.size());
    std::atomic<std::size_t> next{0};
    const auto run_row = [&](std::size_t r) {
      {
        BenchmarkRow& row = rows[r];
        PlannerOptions run = runs[r];
        std::uint64_t counted = 0;  // this run's expansions already in `expansions`
        if (reporter.active()) {
          run.progress = [&](const Progress& p) {
            expansions += p.expansions - counted;
            counted = p.expansions;
            reporter.report({"bench", runs_done.load(), total, expansions.load()});
          };
        }
        const auto plan_counted = [&](const PlannerOptions& options_of_run) {
          counted = 0;
          Plan plan = session.plan(options_of_run);
          if (reporter.active()) {
            expansions += plan.stats.expanded - std::min(counted, plan.stats.expanded);
            reporter.report({"bench", ++runs_done, total, expansions.load()});
          }
          return plan;
        };
        row.plan = plan_counted(run);
        row.shares = mode_shares(row.plan.smoothed);
        row.exposure = path_exposure(session, row.plan.smoothed);
        if (options.simulate_runs > 0 && row.plan.status == PlanStatus::kFound) {
          SimulatePlanOptions simulate;
          simulate.simulation.runs = options.simulate_runs;
          simulate.simulation.seed = options.simulate_seed;
          simulate.simulation.cancel = options.planner.cancel;
          // The run's limits bound its Monte Carlo too (a partial one keeps runs 0..k-1).
          simulate.simulation.time_limit_s = options.planner.time_limit_s;
          simulate.simulation.memory_limit_bytes = options.planner.memory_limit_bytes;
          simulate.simulation.keep_partial = true;
          auto flown = simulate_plan(session, row.plan, simulate);
          if (flown) row.simulation = std::move(*flown);
        }
        const auto write_and_tell = [&](const Plan& plan, std::string_view suffix,
                                        std::string& written_to) {
          if (!options.output_dir.empty() && !errors[r]) {
            written_to = (plans_dir / plan_file_name(row, suffix)).string();
            if (Status written = write_plan(plan, written_to, {.record_time = options.record_time});
                !written) {
              errors[r] = written.error();
            }
          }
          if (options.progress) {
            const std::lock_guard lock(progress_mutex);
            options.progress(progress_line(++done, total, row, plan));
          }
        };
        write_and_tell(row.plan, "", row.plan_file);
        if (with_pareto) {
          PlannerOptions pareto = run;
          pareto.search = SearchKind::kPareto;
          row.pareto = plan_counted(pareto);
          write_and_tell(*row.pareto, "-pareto", row.pareto_plan_file);
        }
      }
    };
    const auto worker = [&] {
      for (std::size_t r = next++; r < rows.size(); r = next++) {
        BenchmarkRow& row = rows[r];
        if (options.planner.cancel != nullptr && options.planner.cancel->load()) {
          // Interrupted before this run started: it produced nothing, so its plan file (from an
          // earlier bench, maybe) is left as it is.
          row.plan.status = PlanStatus::kBudgetExceeded;
          row.plan.reason = PlanReason::kNotRun;
          row.plan.message = "not run: interrupted before it started";
          continue;
        }
        // An exception must not leave the thread (std::terminate): out of memory is this run's
        // budget, anything else a bug, and either ends the bench with its message.
        try {
          run_row(r);
        } catch (const std::bad_alloc&) {
          errors[r] = make_error(ErrorCode::kBudgetExceeded,
                                 "out of memory planning " + row.scenario + " " + row.modes +
                                     " (try --memory-limit or fewer --jobs)");
        } catch (const std::exception& e) {
          errors[r] = make_error(ErrorCode::kInternal, std::string("unexpected error planning ") +
                                                           row.scenario + " " + row.modes + ": " +
                                                           e.what());
        }
      }
    };
    const int jobs = std::max(1, std::min(options.jobs, int(rows.size())));
    std::vector<std::thread> threads;
    for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads) t.join();
    for (const auto& error : errors) {
      if (error) return *error;
    }
    if (on_scenario) {
      if (Status done_ok = on_scenario(session, rows); !done_ok) return done_ok.error();
    }
    for (BenchmarkRow& row : rows) result.rows.push_back(std::move(row));
  }
  return result;
}

std::string benchmark_table(const BenchmarkResult& result) {
  std::string table =
      "| scenario | modes | model | status | cost (m^3) | length (m) | flight (s) | ins | gps | "
      "optical flow | landmark | waypoint | wall | expanded | planning (ms) |\n"
      "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const BenchmarkRow& row : result.rows) {
    const Plan& p = row.plan;
    const bool found = p.status == PlanStatus::kFound;
    const auto cell = [&](double value, int decimals) {
      return found ? fixed(value, decimals) : std::string("-");
    };
    const auto pct = [&](double share) { return found ? fixed(100.0 * share, 0) + "%" : "-"; };
    table += "| " + row.scenario + " | " + row.modes + " | " +
             std::string(to_string(row.execution_model)) + " | " +
             std::string(to_string(p.status)) + " | " + cell(p.smoothed.cost_m3, 0) + " | " +
             cell(p.smoothed.length_m, 1) + " | " + cell(p.smoothed.flight_time_s(), 1) + " | " +
             pct(row.shares.navigation[0]) + " | " + pct(row.shares.navigation[1]) + " | " +
             pct(row.shares.navigation[2]) + " | " + pct(row.shares.navigation[3]) + " | " +
             pct(row.shares.guidance[0]) + " | " + pct(row.shares.guidance[1]) + " | " +
             std::to_string(p.stats.expanded) + " | " + fixed(p.stats.time_ms, 0) + " |\n";
  }
  return table;
}

}  // namespace corridor
