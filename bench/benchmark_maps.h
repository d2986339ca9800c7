// Maps shared by the benchmarks, so that every benchmark of the same name measures the same map.
#pragma once

#include "corridor/map/lattice.h"

namespace corridor::bench {

// The paper's benchmark frame (101 x 101 x 14 nodes at 2 x 2 x 3 m, flat ground) with a grid of
// 20 m x 20 m buildings 12 to 30 m high, a few lots left open.
inline OccupancyMap city_map() {
  OccupancyMap map(LatticeGeometry{Vec3(-100, -50, 0), Vec3(2, 2, 3), NodeIndex{101, 101, 14}});
  apply_flat_terrain(map, 0.0);
  int index = 0;
  for (double x = -80.0; x <= 60.0; x += 40.0) {
    for (double y = -30.0; y <= 110.0; y += 40.0, ++index) {
      if (index % 5 == 3) continue;  // a few open lots
      const double height = 12.0 + 6.0 * (index % 4);
      apply_box(map, {Vec3(x, y, 0.0), Vec3(x + 20.0, y + 20.0, height), Label::kBuilding});
    }
  }
  return map;
}

}  // namespace corridor::bench
