// The sky view of the availability maps on block cities of growing extent (issue 16): the exact
// field (`sky_view_angles`: every column's walk finds each sector's largest tangent) against the
// GPS decision that compute() uses (`sky_view_bounds`: each walk stops once the threshold is
// decided), and the whole maps. The city is the pattern of scripts/synthetic_city.py: 50 m blocks
// on an 80 m pitch, 18 to 45 m tall, at 2 x 2 x 3 m.
#include <benchmark/benchmark.h>

#include <numbers>

#include "corridor/availability/availability_maps.h"

namespace corridor {
namespace {

OccupancyMap block_city(int columns, int layers) {
  OccupancyMap map(
      LatticeGeometry{Vec3(-20, -20, 0), Vec3(2, 2, 3), NodeIndex{columns, columns, layers}});
  apply_flat_terrain(map, 0.0);
  const double extent = 2.0 * (columns - 1) - 20.0;
  int index = 0;
  for (double x = 10.0; x + 50.0 <= extent; x += 80.0) {
    for (double y = 10.0; y + 50.0 <= extent; y += 80.0, ++index) {
      const double height = 18.0 + 3.0 * double((index * 7 + 3) % 10);  // 18 to 45 m
      apply_box(map, {Vec3(x, y, 0.0), Vec3(x + 50.0, y + 50.0, height), Label::kBuilding});
    }
  }
  return map;
}

void BM_SkyViewExact(benchmark::State& state) {
  const OccupancyMap map = block_city(int(state.range(0)), 20);
  for (auto _ : state) benchmark::DoNotOptimize(sky_view_angles(map));
  state.counters["columns"] = double(map.geometry().column_count());
}

void BM_SkyViewDecision(benchmark::State& state) {
  const OccupancyMap map = block_city(int(state.range(0)), 20);
  const double threshold_rad = 90.0 * std::numbers::pi / 180.0;
  for (auto _ : state) benchmark::DoNotOptimize(sky_view_bounds(map, threshold_rad));
  state.counters["columns"] = double(map.geometry().column_count());
}

void BM_AvailabilityMaps(benchmark::State& state) {
  const OccupancyMap map = block_city(int(state.range(0)), 20);
  for (auto _ : state) {
    benchmark::DoNotOptimize(AvailabilityMaps::compute(map, {}, AvailabilityParams{}));
  }
}

BENCHMARK(BM_SkyViewExact)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkyViewDecision)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AvailabilityMaps)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace corridor
