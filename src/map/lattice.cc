#include "corridor/map/lattice.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace corridor {

std::string_view to_string(Label label) {
  switch (label) {
    case Label::kFree:
      return "free";
    case Label::kBuilding:
      return "building";
    case Label::kOther:
      return "other";
    case Label::kGround:
      return "ground";
  }
  return "unknown";
}

NodeIndex LatticeGeometry::nearest_unclamped(const Vec3& p) const {
  const Vec3 f = ((p - origin).array() / resolution.array()).round();
  return {int(f.x()), int(f.y()), int(f.z())};
}

std::optional<NodeIndex> LatticeGeometry::nearest(const Vec3& p) const {
  const Vec3 f = ((p - origin).array() / resolution.array()).round();
  // Compare in floating point first so that far-away points cannot overflow int.
  if (!f.allFinite() || (f.array() < 0.0).any() || f.x() >= size.i || f.y() >= size.j ||
      f.z() >= size.k) {
    return std::nullopt;
  }
  return NodeIndex{int(f.x()), int(f.y()), int(f.z())};
}

OccupancyMap::OccupancyMap(const LatticeGeometry& geometry)
    : geometry_(geometry),
      labels_(geometry.node_count(), Label::kFree),
      terrain_(geometry.column_count(), -std::numeric_limits<double>::infinity()) {}

double OccupancyMap::height_above_terrain(const Vec3& p) const {
  const NodeIndex n = geometry_.nearest_unclamped(p);
  const int i = std::clamp(n.i, 0, geometry_.size.i - 1);
  const int j = std::clamp(n.j, 0, geometry_.size.j - 1);
  return p.z() - terrain_elevation(i, j);
}

std::size_t OccupancyMap::occupied_count() const {
  return std::size_t(std::count_if(labels_.begin(), labels_.end(), is_occupied));
}

namespace {

// Tolerance so that a node lying on a box face or on the terrain surface counts as inside
// although its coordinate is the product of a float origin and resolution.
double boundary_tolerance(const LatticeGeometry& g) { return 1e-9 * g.resolution.maxCoeff(); }

// Index range [lo, hi] of the nodes whose coordinate lies in [a, b] on one axis.
std::pair<int, int> index_range(double a, double b, double origin, double res, int size,
                                double tol) {
  // Clamp in floating point before converting: a far-away box must not overflow int.
  const double lo = std::clamp(std::ceil((a - tol - origin) / res), 0.0, double(size));
  const double hi = std::clamp(std::floor((b + tol - origin) / res), -1.0, double(size - 1));
  return {int(lo), int(hi)};
}

}  // namespace

void apply_flat_terrain(OccupancyMap& map, double z) {
  const LatticeGeometry& g = map.geometry();
  const double tol = boundary_tolerance(g);
  const auto [k0, k1] = index_range(-std::numeric_limits<double>::infinity(), z, g.origin.z(),
                                    g.resolution.z(), g.size.k, tol);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) map.set_terrain_elevation(i, j, z);
  }
  for (int k = k0; k <= k1; ++k) {
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) map.set_label(g.id({i, j, k}), Label::kGround);
    }
  }
}

void apply_box(OccupancyMap& map, const BoxObstacle& box) {
  const LatticeGeometry& g = map.geometry();
  const double tol = boundary_tolerance(g);
  const auto [i0, i1] =
      index_range(box.min.x(), box.max.x(), g.origin.x(), g.resolution.x(), g.size.i, tol);
  const auto [j0, j1] =
      index_range(box.min.y(), box.max.y(), g.origin.y(), g.resolution.y(), g.size.j, tol);
  const auto [k0, k1] =
      index_range(box.min.z(), box.max.z(), g.origin.z(), g.resolution.z(), g.size.k, tol);
  for (int k = k0; k <= k1; ++k) {
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) map.set_label(g.id({i, j, k}), box.label);
    }
  }
}

}  // namespace corridor
