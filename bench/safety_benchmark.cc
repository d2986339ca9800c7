// Cost of the safety queries, the other half of the planner's inner loop: posable at a node and
// traversable along a 26-neighbour edge, exact (scan of the bounding box) against the distance
// field's fast path (falls back to the exact scan when the clearance does not prove the answer).
//
// The map is like the paper's benchmark: 101 x 101 x 14 nodes at (2, 2, 3) m from (-100, -50, 0),
// flat ground at z = 0 and a grid of 20 m x 20 m buildings of varied height. Queries are drawn
// once (seeded) at free nodes above the ground with the benchmark's safety distance (8, 8, 6) m
// and position sigmas of 0.2 to 4 m, then cycled, so each figure is an average over open space,
// street canyons and building edges.
#include <benchmark/benchmark.h>

#include "benchmark_maps.h"

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "corridor/map/lattice.h"
#include "corridor/safety/safety.h"

namespace corridor {
namespace {

using bench::city_map;

struct Query {
  Vec3 a, b;
  Mat3 M_a, M_b;
};

Mat3 random_covariance(std::mt19937_64& rng, double sigma_max) {
  std::uniform_real_distribution<double> sigma(0.2, sigma_max);
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  const Mat3 R = q.toRotationMatrix();
  const Vec3 s(sigma(rng), sigma(rng), sigma(rng));
  return R * s.cwiseAbs2().asDiagonal() * R.transpose();
}

std::vector<Query> make_queries(const OccupancyMap& map, int count) {
  const LatticeGeometry& g = map.geometry();
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> di(0, g.size.i - 1), dj(0, g.size.j - 1), dk(1, g.size.k - 1),
      step(-1, 1);
  const Mat3 S = safety_shape(Vec3(8, 8, 6));
  std::vector<Query> queries;
  while (int(queries.size()) < count) {
    const NodeIndex n{di(rng), dj(rng), dk(rng)};
    const NodeIndex m{n.i + step(rng), n.j + step(rng), n.k + step(rng)};
    if (m == n || !g.contains(m) || map.occupied(n) || map.occupied(m)) continue;
    const Mat3 E = random_covariance(rng, 4.0);
    // The belief grows a little along the edge, as in INS-only flight.
    const Mat3 E_next = E + 0.1 * random_covariance(rng, 2.0);
    queries.push_back(
        {g.position(n), g.position(m), augmented_shape(E, S), augmented_shape(E_next, S)});
  }
  return queries;
}

const OccupancyMap& shared_map() {
  static const OccupancyMap map = city_map();
  return map;
}

const std::vector<Query>& shared_queries() {
  static const std::vector<Query> queries = make_queries(shared_map(), 4096);
  return queries;
}

void BM_DistanceFieldBuild(benchmark::State& state) {
  for (auto _ : state) {
    DistanceFieldSafetyTest field(shared_map());
    benchmark::DoNotOptimize(field);
  }
}
BENCHMARK(BM_DistanceFieldBuild)->Unit(benchmark::kMillisecond);

template <typename Test>
void BM_Posable(benchmark::State& state) {
  const Test test(shared_map());
  const std::vector<Query>& queries = shared_queries();
  std::size_t k = 0, accepted = 0;
  for (auto _ : state) {
    const Query& q = queries[k++ % queries.size()];
    const bool posable = test.posable(q.a, q.M_a);
    accepted += posable;
    benchmark::DoNotOptimize(posable);
  }
  state.counters["accepted"] = double(accepted) / double(k);
}
BENCHMARK_TEMPLATE(BM_Posable, ExactSafetyTest);
BENCHMARK_TEMPLATE(BM_Posable, DistanceFieldSafetyTest);

template <typename Test>
void BM_Traversable(benchmark::State& state) {
  const Test test(shared_map());
  const std::vector<Query>& queries = shared_queries();
  std::size_t k = 0, accepted = 0;
  for (auto _ : state) {
    const Query& q = queries[k++ % queries.size()];
    const bool traversable = test.traversable(q.a, q.M_a, q.b, q.M_b);
    accepted += traversable;
    benchmark::DoNotOptimize(traversable);
  }
  state.counters["accepted"] = double(accepted) / double(k);
}
BENCHMARK_TEMPLATE(BM_Traversable, ExactSafetyTest);
BENCHMARK_TEMPLATE(BM_Traversable, DistanceFieldSafetyTest);

// The sweep alone, as the planner calls it once both ends are known posable.
template <typename Test>
void BM_SweepClear(benchmark::State& state) {
  const Test test(shared_map());
  std::vector<Query> posable_queries;
  for (const Query& q : shared_queries()) {
    if (test.posable(q.a, q.M_a) && test.posable(q.b, q.M_b)) posable_queries.push_back(q);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Query& q = posable_queries[k++ % posable_queries.size()];
    benchmark::DoNotOptimize(test.sweep_clear(q.a, q.M_a, q.b, q.M_b));
  }
}
BENCHMARK_TEMPLATE(BM_SweepClear, ExactSafetyTest);
BENCHMARK_TEMPLATE(BM_SweepClear, DistanceFieldSafetyTest);

// One swept-set point query with the per-edge work done once.
void BM_EdgeSweepContains(benchmark::State& state) {
  const Query& q = shared_queries()[7];
  const EdgeSweep sweep(q.a, q.M_a, q.b, q.M_b);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> offset(-15.0, 15.0);
  std::vector<Vec3> points(1024);
  for (Vec3& p : points) p = q.a + Vec3(offset(rng), offset(rng), offset(rng));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sweep.contains(points[k++ % points.size()]));
}
BENCHMARK(BM_EdgeSweepContains);

void BM_EdgeSweepBuild(benchmark::State& state) {
  const Query& q = shared_queries()[7];
  for (auto _ : state) {
    EdgeSweep sweep(q.a, q.M_a, q.b, q.M_b);
    benchmark::DoNotOptimize(sweep);
  }
}
BENCHMARK(BM_EdgeSweepBuild);

}  // namespace
}  // namespace corridor
