// Small lattices for the availability tests: a geometry from its three parts, one label set.
#pragma once

#include "corridor/map/lattice.h"

namespace corridor {

inline LatticeGeometry make_geometry(Vec3 origin, Vec3 resolution, NodeIndex size) {
  LatticeGeometry g;
  g.origin = origin;
  g.resolution = resolution;
  g.size = size;
  return g;
}

inline void set(OccupancyMap& map, int i, int j, int k, Label label) {
  map.set_label(map.geometry().id({i, j, k}), label);
}

}  // namespace corridor
