// Cost of propagating the belief (P, E, C) along one edge: the planner's inner loop.
//
// A typical lattice edge is the 3D diagonal sqrt(2^2 + 2^2 + 3^2) = 4.12 m of the benchmark map,
// flown at 3.5 m/s in 1.18 s, i.e. 12 sub-steps; the 14-sub-step edge below (4.9 m) is a long
// one. Arguments: navigation mode, guidance mode, execution model, and whether the propagator has
// precomputed its run transfers for the edge and is given a wall-run cache (as the planner's
// does for every lattice move).
#include <benchmark/benchmark.h>

#include <array>
#include <span>
#include <vector>

#include "corridor/core/wall.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/map/lattice.h"

namespace corridor {
namespace {

template <int N>
void BM_PropagateEdge(benchmark::State& state) {
  const auto navigation = NavigationMode(state.range(0));
  const auto guidance = GuidanceMode(state.range(1));
  const auto kind = ExecutionModelKind(state.range(2));

  OccupancyMap map(LatticeGeometry{Vec3(-100, -50, 0), Vec3(2, 2, 3), NodeIndex{101, 101, 14}});
  apply_flat_terrain(map, 0.0);
  EdgePropagator<N> propagator(NavigationParams{}, GuidanceParams{}, kind);
  const double duration = 4.9 / 3.5;
  if (state.range(3) != 0) propagator.precompute_runs(std::span<const double>(&duration, 1));
  const std::vector<Vec3> landmarks = {Vec3(3, 2, 0), Vec3(-2, 4, 0)};

  EdgeSpec edge;
  edge.from = Vec3(0, 0, 12);
  edge.to = Vec3(4.9, 0, 12);  // 1.4 s: 14 sub-steps of 0.1 s
  edge.navigation = navigation;
  edge.guidance = guidance;
  edge.reference = to_reference(Wall{Vec3(0, -1, 0), 6.0, Vec3(2, 6, 12)});
  edge.landmarks = landmarks;

  // Two start beliefs, alternated, so that no edge finds its filter in the cache's memo (which
  // holds the last edge's): each iteration is a whole edge, as the first of a move's pair.
  const std::array<Belief<N>, 2> starts = {
      propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4)),
      propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.41))};
  std::vector<ScalarMeasurement> scratch;
  scratch.reserve(32);
  // The planner's evaluator keeps one; after the first iteration the wall's table is cached.
  GuidanceRunCache<N> wall_runs;
  GuidanceRunCache<N>* cache = state.range(3) != 0 ? &wall_runs : nullptr;
  std::size_t i = 0;
  for (auto _ : state) {
    Belief<N> belief = starts[i++ & 1u];
    propagator.propagate(edge, map, belief, scratch, nullptr, cache);
    benchmark::DoNotOptimize(belief);
  }
}

// Both guidance modes of one move and navigation mode from the same belief, waypoint first, as
// the planner's relax propagates them: the second replays the first's filter (GuidanceRunCache's
// memo). Time per pair; `edges_per_s` counts both edges. Argument: navigation mode.
void BM_PropagateMovePair(benchmark::State& state) {
  const auto navigation = NavigationMode(state.range(0));
  OccupancyMap map(LatticeGeometry{Vec3(-100, -50, 0), Vec3(2, 2, 3), NodeIndex{101, 101, 14}});
  apply_flat_terrain(map, 0.0);
  EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{}, ExecutionModelKind::kJoint);
  const double duration = 4.9 / 3.5;
  propagator.precompute_runs(std::span<const double>(&duration, 1));
  const std::vector<Vec3> landmarks = {Vec3(3, 2, 0), Vec3(-2, 4, 0)};
  EdgeSpec edge;
  edge.from = Vec3(0, 0, 12);
  edge.to = Vec3(4.9, 0, 12);
  edge.navigation = navigation;
  edge.reference = to_reference(Wall{Vec3(0, -1, 0), 6.0, Vec3(2, 6, 12)});
  edge.landmarks = landmarks;
  const std::array<Belief<6>, 2> starts = {
      propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4)),
      propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.41))};
  std::vector<ScalarMeasurement> scratch;
  scratch.reserve(32);
  GuidanceRunCache<6> cache;
  std::size_t i = 0;
  for (auto _ : state) {
    const Belief<6>& start = starts[i++ & 1u];
    for (const GuidanceMode guidance : {GuidanceMode::kWaypoint, GuidanceMode::kWallFollowing}) {
      Belief<6> belief = start;
      edge.guidance = guidance;
      propagator.propagate(edge, map, belief, scratch, nullptr, &cache);
      benchmark::DoNotOptimize(belief);
    }
  }
  state.counters["edges_per_s"] =
      benchmark::Counter(2.0 * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["replayed"] = double(cache.filter_replays()) / double(state.iterations());
}
BENCHMARK(BM_PropagateMovePair)->DenseRange(0, kNavigationModeCount - 1);

// {navigation, guidance, execution model, precomputed runs}
void Modes(benchmark::internal::Benchmark* b) {
  for (int kind = 0; kind < 2; ++kind) {
    for (int nav = 0; nav < kNavigationModeCount; ++nav) b->Args({nav, 0, kind, 0});
    b->Args({0, 1, kind, 0});
  }
  for (int nav = 0; nav < kNavigationModeCount; ++nav) b->Args({nav, 0, 1, 1});
  for (int nav = 0; nav < kNavigationModeCount; ++nav) b->Args({nav, 1, 1, 1});
}

BENCHMARK(BM_PropagateEdge<6>)->Apply(Modes);
BENCHMARK(BM_PropagateEdge<9>)->Args({1, 0, 1, 0})->Args({1, 0, 1, 1});

}  // namespace
}  // namespace corridor
