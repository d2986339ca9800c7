#include <algorithm>
#include <cmath>
#include <numbers>

#include "availability_detail.h"
#include "corridor/availability/availability_maps.h"

namespace corridor {
namespace availability_detail {

namespace {

// Tolerance, in units of the resolution, that keeps a column centre lying on the footprint's
// boundary inside it although h tan(fov / 2) carries rounding.
constexpr double kBoundaryCells = 1e-9;

std::array<double, 2> tan_half(const std::array<double, 2>& fov_deg) {
  return {std::tan(0.5 * fov_deg[0] * std::numbers::pi / 180.0),
          std::tan(0.5 * fov_deg[1] * std::numbers::pi / 180.0)};
}

// Height of node n above the terrain of its own column; NaN or infinite when there is no terrain.
double height_above_own_terrain(const OccupancyMap& map, const NodeIndex& n) {
  return map.geometry().position(n).z() - map.terrain_elevation(n.i, n.j);
}

}  // namespace

void footprint_range(int centre, double half_width_cells, int size, int& lo, int& hi) {
  const double reach = std::floor(half_width_cells + kBoundaryCells);
  const double max_reach = double(size);
  const int r = int(std::min(reach, max_reach));
  lo = std::max(centre - r, 0);
  hi = std::min(centre + r, size - 1);
}

int top_occupied_layer(const OccupancyMap& map, int i, int j) {
  const LatticeGeometry& g = map.geometry();
  for (int k = g.size.k - 1; k >= 0; --k) {
    if (map.occupied(g.id({i, j, k}))) return k;
  }
  return -1;
}

bool elevation_variance_ok(std::int64_t count, std::int64_t sum_k, std::int64_t sum_k2, double dz,
                           double max_variance) {
  // n^2 var(k) = n sum k^2 - (sum k)^2, an exact integer (both terms stay far below 2^63 for any
  // lattice that fits in memory).
  const std::int64_t scaled = count * sum_k2 - sum_k * sum_k;
  if (scaled == 0) return max_variance >= 0.0;
  return dz * dz * double(scaled) / (double(count) * double(count)) <= max_variance;
}

OpticalFlowField::OpticalFlowField(const OccupancyMap& map,
                                   const std::array<double, 2>& camera_fov_deg, double max_variance)
    : map_(map), tan_half_fov_(tan_half(camera_fov_deg)), max_variance_(max_variance) {
  const LatticeGeometry& g = map.geometry();
  const std::size_t stride = std::size_t(g.size.i) + 1;
  const std::size_t cells = stride * (std::size_t(g.size.j) + 1);
  prefix_k_.assign(cells, 0);
  prefix_k2_.assign(cells, 0);
  prefix_empty_.assign(cells, 0);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int top = top_occupied_layer(map, i, j);
      const std::int64_t k = top < 0 ? 0 : top;
      const std::int64_t empty = top < 0 ? 1 : 0;
      const std::size_t here = (std::size_t(j) + 1) * stride + std::size_t(i) + 1;
      const std::size_t left = here - 1;
      const std::size_t down = here - stride;
      const std::size_t diag = down - 1;
      prefix_k_[here] = k + prefix_k_[left] + prefix_k_[down] - prefix_k_[diag];
      prefix_k2_[here] = k * k + prefix_k2_[left] + prefix_k2_[down] - prefix_k2_[diag];
      prefix_empty_[here] = empty + prefix_empty_[left] + prefix_empty_[down] - prefix_empty_[diag];
    }
  }
}

std::int64_t OpticalFlowField::box_sum(const std::vector<std::int64_t>& prefix, int i0, int j0,
                                       int i1, int j1) const {
  const std::size_t stride = std::size_t(map_.geometry().size.i) + 1;
  auto at = [&](int i, int j) { return prefix[std::size_t(j) * stride + std::size_t(i)]; };
  return at(i1 + 1, j1 + 1) - at(i0, j1 + 1) - at(i1 + 1, j0) + at(i0, j0);
}

bool OpticalFlowField::available(const NodeIndex& n) const {
  const LatticeGeometry& g = map_.geometry();
  if (map_.occupied(n)) return false;
  const double h = height_above_own_terrain(map_, n);
  if (!std::isfinite(h) || h <= 0.0) return false;
  int i0, i1, j0, j1;
  footprint_range(n.i, h * tan_half_fov_[0] / g.resolution.x(), g.size.i, i0, i1);
  footprint_range(n.j, h * tan_half_fov_[1] / g.resolution.y(), g.size.j, j0, j1);
  // A column without any occupied node shows ground the map knows nothing about: not flat.
  if (box_sum(prefix_empty_, i0, j0, i1, j1) > 0) return false;
  const std::int64_t count = std::int64_t(i1 - i0 + 1) * std::int64_t(j1 - j0 + 1);
  return elevation_variance_ok(count, box_sum(prefix_k_, i0, j0, i1, j1),
                               box_sum(prefix_k2_, i0, j0, i1, j1), g.resolution.z(),
                               max_variance_);
}

}  // namespace availability_detail

bool optical_flow_available(const OccupancyMap& map, const NodeIndex& n,
                            const AvailabilityParams& params) {
  // Direct sum over the footprint, independent of the prefix sums used by compute().
  using namespace availability_detail;
  const LatticeGeometry& g = map.geometry();
  if (!g.contains(n) || map.occupied(n)) return false;
  const double h = height_above_own_terrain(map, n);
  if (!std::isfinite(h) || h <= 0.0) return false;
  const std::array<double, 2> t = tan_half(params.camera_fov_deg);
  int i0, i1, j0, j1;
  footprint_range(n.i, h * t[0] / g.resolution.x(), g.size.i, i0, i1);
  footprint_range(n.j, h * t[1] / g.resolution.y(), g.size.j, j0, j1);
  std::int64_t count = 0, sum_k = 0, sum_k2 = 0;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const std::int64_t k = top_occupied_layer(map, i, j);
      if (k < 0) return false;
      ++count;
      sum_k += k;
      sum_k2 += k * k;
    }
  }
  return elevation_variance_ok(count, sum_k, sum_k2, g.resolution.z(),
                               params.optical_flow_max_elevation_variance);
}

}  // namespace corridor
