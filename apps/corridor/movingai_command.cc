// `corridor movingai MAP.3dmap SCEN.3dscen`: the plain grid A* baseline on a MovingAI 3D
// benchmark map, each problem's cost checked against the published optimum.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "corridor/baseline/grid_astar.h"
#include "corridor/baseline/movingai.h"
#include "flags.h"

namespace corridor::app {
namespace {

struct MovingAiFlags {
  std::string map;
  std::string scenario;
  std::size_t first = 0;  // 0: every problem
  double tolerance = 1e-6;
  bool summary_only = false;
  std::uint64_t max_voxels = baseline::default_max_voxels();
  double time_limit_s = 0.0;         // 0: no limit
  std::uint64_t max_expansions = 0;  // per problem; 0: no limit
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(middle), values.end());
  if (values.size() % 2 == 1) return values[middle];
  const double upper = values[middle];
  const double lower = *std::max_element(values.begin(), values.begin() + std::ptrdiff_t(middle));
  return 0.5 * (lower + upper);
}

int run_movingai(const MovingAiFlags& flags) {
  auto grid = baseline::read_movingai_map(flags.map, flags.max_voxels);
  if (!grid) {
    std::fprintf(stderr, "%s\n", grid.error().message.c_str());
    return kExitBadInput;
  }
  auto scenario = baseline::read_movingai_scenario(flags.scenario, *grid);
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return kExitBadInput;
  }
  const std::string map_file = std::filesystem::path(flags.map).filename().string();
  if (scenario->map_name != map_file) {
    std::fprintf(stderr, "corridor movingai: warning: %s is for map '%s', not '%s'\n",
                 flags.scenario.c_str(), scenario->map_name.c_str(), map_file.c_str());
  }
  const std::size_t count = flags.first == 0 ? scenario->problems.size()
                                             : std::min(flags.first, scenario->problems.size());

  baseline::GridAStar astar(std::move(grid).value(), baseline::MoveCosts::unit());
  std::vector<double> times_us;
  times_us.reserve(count);
  std::uint64_t expanded = 0;
  double total_us = 0.0, max_error = 0.0;
  std::size_t wrong = 0, over_budget = 0;
  bool out_of_time = false;
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t p = 0; p < count && !interrupted().load(); ++p) {
    if (flags.time_limit_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
            flags.time_limit_s) {
      out_of_time = true;
      break;
    }
    const baseline::MovingAiProblem& problem = scenario->problems[p];
    const auto begin = std::chrono::steady_clock::now();
    const baseline::GridSearchResult result =
        astar.search(problem.start, problem.goal,
                     {.record_path = false, .max_expansions = flags.max_expansions});
    const auto end = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(end - begin).count();
    times_us.push_back(us);
    total_us += us;
    expanded += result.expanded;
    const bool found = result.status == baseline::GridSearchStatus::kFound;
    if (result.status == baseline::GridSearchStatus::kBudgetExceeded) ++over_budget;
    const double error = found ? std::abs(result.cost - problem.optimal_cost)
                               : std::numeric_limits<double>::infinity();
    max_error = std::max(max_error, error);
    if (!(error <= flags.tolerance) &&
        result.status != baseline::GridSearchStatus::kBudgetExceeded) {
      ++wrong;
    }
    if (!flags.summary_only) {
      if (found) {
        std::printf("%zu %.8f %.8f %.2f %llu\n", p, result.cost, problem.optimal_cost, us,
                    static_cast<unsigned long long>(result.expanded));
      } else {
        std::printf("%zu none %.8f %.2f %llu\n", p, problem.optimal_cost, us,
                    static_cast<unsigned long long>(result.expanded));
      }
    }
  }
  const double rate = total_us > 0.0 ? double(expanded) / (total_us * 1e-6) : 0.0;
  std::printf("summary problems %zu max_error %.3g median_us %.2f expansions_per_s %.4g\n",
              times_us.size(), max_error, median(times_us), rate);
  if (interrupted().load()) {
    std::fprintf(stderr, "corridor movingai: interrupted after %zu of %zu problems\n",
                 times_us.size(), count);
    return kExitInterrupted;
  }
  if (wrong == 0 && (out_of_time || over_budget != 0)) {
    if (out_of_time) {
      std::fprintf(stderr,
                   "corridor movingai: time limit of %g s reached after %zu of %zu problems\n",
                   flags.time_limit_s, times_us.size(), count);
    }
    if (over_budget != 0) {
      std::fprintf(
          stderr, "corridor movingai: expansion limit of %llu reached on %zu of %zu problems\n",
          static_cast<unsigned long long>(flags.max_expansions), over_budget, times_us.size());
    }
    return kExitBudget;
  }
  if (wrong != 0) {
    std::fprintf(stderr,
                 "corridor movingai: %zu of %zu problems differ from the scenario's optimal cost "
                 "by more than %g (or were not solved): the scenario was made under other move "
                 "rules, or this is a bug: please report\n",
                 wrong, times_us.size(), flags.tolerance);
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

void add_movingai_command(CLI::App& app) {
  auto flags = std::make_shared<MovingAiFlags>();
  auto* cmd = app.add_subcommand(
      "movingai",
      "Run the plain 26-connected grid A* baseline (distance cost, no uncertainty, no corner "
      "cutting) on a MovingAI 3D benchmark map and scenario; print 'index cost expected time_us "
      "expanded' per problem and a summary line; exit 0 when every cost equals the scenario's "
      "optimal cost within the tolerance, 70 otherwise.");
  cmd->add_option("map", flags->map, "MovingAI voxel map (.3dmap)")->required();
  cmd->add_option("scenario", flags->scenario, "MovingAI scenario (.3dscen) for that map")
      ->required();
  cmd->add_option("--first", flags->first, "Run only the first N problems")
      ->check(integer_in(1, std::uint64_t{1} << 40));
  cmd->add_option("--tolerance", flags->tolerance,
                  "Largest accepted difference from the scenario's optimal cost (voxel units)")
      ->check(number_in(0.0, 1e9))
      ->capture_default_str();
  cmd->add_flag("--summary-only", flags->summary_only, "Print only the summary line");
  cmd->add_option("--max-voxels", flags->max_voxels,
                  "Refuse maps with more voxels than this (default: what half this machine's "
                  "memory holds at ~17 bytes per voxel)")
      ->check(integer_in(1, std::uint64_t{1} << 62))
      ->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s,
                  "Stop starting problems after this many seconds; exit 3 (0: no limit)")
      ->check(number_in(0.0, kMaxSeconds))
      ->capture_default_str();
  cmd->add_option("--max-expansions", flags->max_expansions,
                  "Give up a problem after this many expansions; exit 3 (0: no limit)")
      ->check(integer_in(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_movingai(*flags); });
}

}  // namespace corridor::app
