// Cost of bringing a real city in (issue 13): reading Delfshaven's CityJSON (853 LoD2
// buildings, 1.3 MB) and voxelizing it at 2 x 2 x 3 m over its 1045 m x 650 m, 60 m high
// (524 x 326 x 21 nodes), with terrain. Target: read + voxelize under 2 s and 500 MB.
//
// BM_CityRead: parse + build the model (JSON DOM, vertices, surfaces, closure checks, ground).
// BM_CityVoxelize/0: the voxelizer alone on the model read once, by cells (the default, every
// surface clipped to the prisms of the columns it meets); /1: by centres alone (the old rule):
// the difference is what the conservative rule costs.
// BM_CityImport: both, as a scenario load does; counter peak_rss_mb is the process's peak
// resident set (getrusage), which bounds the memory of one import.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <string>

#include "corridor/city/cityjson.h"
#include "corridor/city/voxelize.h"

namespace corridor::city {
namespace {

const std::string kFile = std::string(CORRIDOR_SOURCE_DIR) + "/data/cities/delfshaven.city.json";

LatticeGeometry delfshaven_lattice(const CityModel& local) {
  LatticeGeometry g;
  g.origin = Vec3(0.0, 0.0, 0.0);
  g.resolution = Vec3(2.0, 2.0, 3.0);
  g.size = {int(local.box.max.x() / 2.0) + 2, int(local.box.max.y() / 2.0) + 2, 21};
  return g;
}

CityModel read_local() {
  Result<CityModel> m = read_cityjson(kFile);
  if (!m) return {};
  translate(*m, -Vec3(m->box.min.x(), m->box.min.y(), 0.0));
  return std::move(*m);
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

void BM_CityRead(benchmark::State& state) {
  for (auto _ : state) {
    Result<CityModel> m = read_cityjson(kFile);
    if (!m) {
      state.SkipWithError(m.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(m->objects.data());
  }
}
BENCHMARK(BM_CityRead)->Unit(benchmark::kMillisecond);

void BM_CityVoxelize(benchmark::State& state) {
  const CityModel m = read_local();
  const LatticeGeometry g = delfshaven_lattice(m);
  VoxelizeOptions options;
  options.rule = state.range(0) == 0 ? VoxelRule::kCell : VoxelRule::kCentre;
  for (auto _ : state) {
    OccupancyMap map(g);
    const Result<VoxelizeReport> r = voxelize(m, map, options);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(r->building_nodes);
  }
  state.counters["nodes"] = double(g.node_count());
}
BENCHMARK(BM_CityVoxelize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CityImport(benchmark::State& state) {
  std::size_t building_nodes = 0;
  for (auto _ : state) {
    const CityModel m = read_local();
    OccupancyMap map(delfshaven_lattice(m));
    const Result<VoxelizeReport> r = voxelize(m, map);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    building_nodes = r->building_nodes;
  }
  state.counters["building_nodes"] = double(building_nodes);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_CityImport)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace corridor::city
