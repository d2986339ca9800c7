// Cost of propagating the belief (P, E, C) along one edge: the planner's inner loop.
//
// A typical lattice edge is the 3D diagonal sqrt(2^2 + 2^2 + 3^2) = 4.12 m of the benchmark map,
// flown at 3.5 m/s in 1.18 s, i.e. 12 sub-steps; the 14-sub-step edge below (4.9 m) is a long
// one. Arguments: navigation mode, guidance mode, execution model, and whether the propagator has
// precomputed its run transfers for the edge and is given a wall-run cache (as the planner's
// does for every lattice move).
#include <benchmark/benchmark.h>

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

  const Belief<N> start = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  std::vector<ScalarMeasurement> scratch;
  scratch.reserve(32);
  // The planner's evaluator keeps one; after the first iteration the wall's table is cached.
  GuidanceRunCache<N> wall_runs;
  GuidanceRunCache<N>* cache = state.range(3) != 0 ? &wall_runs : nullptr;
  for (auto _ : state) {
    Belief<N> belief = start;
    propagator.propagate(edge, map, belief, scratch, nullptr, cache);
    benchmark::DoNotOptimize(belief);
  }
}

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
