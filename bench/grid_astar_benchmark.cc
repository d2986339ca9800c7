// Throughput of the plain grid A* baseline (corridor::baseline::GridAStar).
//
// - MovingAiSimple: the MovingAI 3D sample Simple.3dmap with its 10000 problems, cycled (time per
//   iteration = mean time per problem). The files are looked up in $CORRIDOR_MOVINGAI_DIR, else
//   in ../shared/movingai next to the source tree (CORRIDOR_SOURCE_DIR, when the build defines
//   it), else in ../shared/movingai from the working directory; skipped when absent.
// - RandomGrid: a 64^3 grid with 25% of the voxels blocked at random (seeded), random problems
//   between free voxels: dense clutter, where every expansion meets blocked boxes.
// - CityLattice: the project's own lattice, as in the paper's benchmark (101 x 101 x 14 nodes at
//   2 x 2 x 3 m, ground and a block grid of buildings), through voxel_grid_from with costs in
//   metres: the baseline the strategy planner is compared with.
// - BuildPlanner: the planner's per-grid set-up (the allowed moves of every voxel) on Simple.3dmap.
//
// Counters: expansions_per_s (a rate over the measured time) and expanded per problem.
#include <benchmark/benchmark.h>

#include "benchmark_maps.h"

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "corridor/baseline/grid_astar.h"
#include "corridor/baseline/movingai.h"

namespace corridor::baseline {
namespace {

struct Problem {
  NodeIndex start, goal;
};

std::filesystem::path movingai_dir() {
  if (const char* dir = std::getenv("CORRIDOR_MOVINGAI_DIR")) return dir;
#ifdef CORRIDOR_SOURCE_DIR
  return std::filesystem::path(CORRIDOR_SOURCE_DIR) / ".." / "shared" / "movingai";
#else
  return std::filesystem::path("..") / "shared" / "movingai";
#endif
}

void run_problems(benchmark::State& state, GridAStar& astar, const std::vector<Problem>& problems) {
  std::size_t next = 0;
  std::uint64_t expanded = 0, solved = 0;
  for (auto _ : state) {
    const Problem& problem = problems[next];
    next = next + 1 == problems.size() ? 0 : next + 1;
    const GridSearchResult result = astar.search(problem.start, problem.goal, {false, 0});
    expanded += result.expanded;
    solved += result.status == GridSearchStatus::kFound;
    benchmark::DoNotOptimize(result.cost);
  }
  state.counters["expansions_per_s"] =
      benchmark::Counter(double(expanded), benchmark::Counter::kIsRate);
  state.counters["expanded"] =
      benchmark::Counter(double(expanded), benchmark::Counter::kAvgIterations);
  state.counters["solved"] = benchmark::Counter(double(solved), benchmark::Counter::kAvgIterations);
}

struct MovingAiSample {
  std::string error;  // empty when loaded
  std::unique_ptr<GridAStar> astar;
  std::vector<Problem> problems;
};

MovingAiSample& simple_sample() {
  static MovingAiSample sample = [] {
    MovingAiSample s;
    const std::filesystem::path dir = movingai_dir();
    auto grid = read_movingai_map((dir / "Simple.3dmap").string());
    if (!grid) {
      s.error = grid.error().message + " (set CORRIDOR_MOVINGAI_DIR)";
      return s;
    }
    auto scenario = read_movingai_scenario((dir / "Simple.3dmap.3dscen").string(), *grid);
    if (!scenario) {
      s.error = scenario.error().message;
      return s;
    }
    for (const MovingAiProblem& p : scenario->problems) s.problems.push_back({p.start, p.goal});
    s.astar = std::make_unique<GridAStar>(std::move(grid).value());
    return s;
  }();
  return sample;
}

void BM_MovingAiSimple(benchmark::State& state) {
  MovingAiSample& sample = simple_sample();
  if (!sample.error.empty()) {
    state.SkipWithError(sample.error.c_str());
    return;
  }
  run_problems(state, *sample.astar, sample.problems);
}
// Exactly one pass over the 10000 problems, so that the mean is the scenario's.
BENCHMARK(BM_MovingAiSimple)->Unit(benchmark::kMicrosecond)->Iterations(10000);

std::vector<Problem> random_problems(const VoxelGrid& grid, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const NodeIndex& size = grid.size();
  std::uniform_int_distribution<int> di(0, size.i - 1), dj(0, size.j - 1), dk(0, size.k - 1);
  std::vector<Problem> problems;
  while (int(problems.size()) < count) {
    const NodeIndex s{di(rng), dj(rng), dk(rng)}, t{di(rng), dj(rng), dk(rng)};
    if (!grid.blocked(s) && !grid.blocked(t)) problems.push_back({s, t});
  }
  return problems;
}

void BM_RandomGrid(benchmark::State& state) {
  auto grid = VoxelGrid::create({64, 64, 64});
  std::mt19937_64 rng(5);
  std::bernoulli_distribution blocked(0.25);
  for (int k = 0; k < 64; ++k) {
    for (int j = 0; j < 64; ++j) {
      for (int i = 0; i < 64; ++i) grid->set_blocked({i, j, k}, blocked(rng));
    }
  }
  const std::vector<Problem> problems = random_problems(*grid, 256, 9);
  GridAStar astar(std::move(grid).value());
  run_problems(state, astar, problems);
}
BENCHMARK(BM_RandomGrid)->Unit(benchmark::kMicrosecond);

using bench::city_map;

void BM_CityLattice(benchmark::State& state) {
  const OccupancyMap map = city_map();
  auto grid = voxel_grid_from(map);
  if (!grid) {
    state.SkipWithError(grid.error().message.c_str());
    return;
  }
  const std::vector<Problem> problems = random_problems(*grid, 256, 13);
  GridAStar astar(std::move(grid).value(), lattice_move_costs(map.geometry()));
  run_problems(state, astar, problems);
}
BENCHMARK(BM_CityLattice)->Unit(benchmark::kMicrosecond);

void BM_BuildPlanner(benchmark::State& state) {
  const std::filesystem::path dir = movingai_dir();
  auto grid = read_movingai_map((dir / "Simple.3dmap").string());
  if (!grid) {
    state.SkipWithError(grid.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    GridAStar astar(*grid);
    benchmark::DoNotOptimize(astar);
  }
  state.counters["voxels_per_s"] = benchmark::Counter(
      double(grid->voxel_count()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BuildPlanner)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace corridor::baseline
