#include <algorithm>
#include <cmath>
#include <numbers>

#include "availability_detail.h"
#include "corridor/availability/availability_maps.h"

namespace corridor {
namespace availability_detail {

int bearing_sector(double dx, double dy) {
  double sectors = std::atan2(dy, dx) * (36.0 / std::numbers::pi);  // 5 deg units
  if (sectors < 0.0) sectors += kSectorCount;
  const double nearest = std::round(sectors);
  if (std::abs(sectors - nearest) < 1e-9) sectors = nearest;
  const int s = int(std::floor(sectors));
  return s >= kSectorCount ? s - kSectorCount : s;
}

double sky_view_from_tangents(const std::array<double, kSectorCount>& tangents) {
  // With a = tan theta(s), b = tan theta(s + 36): theta(s) + theta(s + 36) = f, and
  // cot f = (1 - a b) / (a + b) decreases with f on (0, pi), so the narrowest plane is the one
  // with the smallest cot and only one atan is needed: sky = pi - f = pi/2 + atan(cot f).
  double min_cot = 0.0;
  bool any = false;
  for (int p = 0; p < kPlaneCount; ++p) {
    const double a = tangents[std::size_t(p)];
    const double b = tangents[std::size_t(p) + std::size_t(kPlaneCount)];
    if (a + b <= 0.0) continue;
    const double cot = (1.0 - a * b) / (a + b);
    if (!any || cot < min_cot) min_cot = cot;
    any = true;
  }
  return any ? 0.5 * std::numbers::pi + std::atan(min_cot) : std::numbers::pi;
}

namespace {

int top_non_ground_layer(const OccupancyMap& map, int i, int j) {
  const LatticeGeometry& g = map.geometry();
  for (int k = g.size.k - 1; k >= 0; --k) {
    const Label label = map.label(g.id({i, j, k}));
    if (label == Label::kBuilding || label == Label::kOther) return k;
  }
  return -1;
}

}  // namespace

SkyViewField::SkyViewField(const OccupancyMap& map) : map_(map) {
  const LatticeGeometry& g = map.geometry();
  top_non_ground_.assign(g.column_count(), -1);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int top = top_non_ground_layer(map, i, j);
      top_non_ground_[g.column(i, j)] = top;
      if (top >= 0) obstacles_.push_back({i, j, top});
    }
  }
  const int wi = 2 * g.size.i - 1;
  const int wj = 2 * g.size.j - 1;
  offset_sector_.assign(std::size_t(wi) * std::size_t(wj), 0);
  offset_inverse_distance_.assign(offset_sector_.size(), 0.0);
  for (int dj = -(g.size.j - 1); dj < g.size.j; ++dj) {
    for (int di = -(g.size.i - 1); di < g.size.i; ++di) {
      if (di == 0 && dj == 0) continue;
      const std::size_t o =
          std::size_t(dj + g.size.j - 1) * std::size_t(wi) + std::size_t(di + g.size.i - 1);
      const double dx = di * g.resolution.x();
      const double dy = dj * g.resolution.y();
      offset_sector_[o] = std::uint8_t(bearing_sector(dx, dy));
      offset_inverse_distance_[o] = 1.0 / std::hypot(dx, dy);
    }
  }
}

void SkyViewField::compute_row(int j, std::vector<double>& sky, const StopCondition* stop) const {
  const LatticeGeometry& g = map_.geometry();
  const int nk = g.size.k;
  const double dz = g.resolution.z();
  const int wi = 2 * g.size.i - 1;
  // tangents[s * nk + k]: layers contiguous, so that one obstacle column updates every layer of
  // a node column in a tight loop after a single look-up of its bearing and distance.
  std::vector<double> tangents(std::size_t(kSectorCount) * std::size_t(nk));
  std::array<double, kSectorCount> node_tangents;
  for (int i = 0; i < g.size.i; ++i) {
    // One column costs a pass over every obstacle column of the map.
    if (stop_requested(stop, "availability maps (GPS sky view)")) return;
    // An obstacle straight overhead (horizontal distance 0) is at 90 deg in every bearing: no sky
    // at all. One below in the own column is below the horizon and does not count.
    const int own_top = top_non_ground_[g.column(i, j)];
    const int first_open = std::max(own_top + 1, 0);
    if (first_open >= nk) {
      for (int k = 0; k < nk; ++k) sky[g.id({i, j, k})] = 0.0;
      continue;
    }
    std::fill(tangents.begin(), tangents.end(), 0.0);
    for (const ObstacleColumn& o : obstacles_) {
      // Only layers below the column's top see it above the horizon (elevation grows with
      // height, so the column's top node is its highest elevation at any distance).
      const int k_end = std::min(o.top_k, nk);
      if (k_end <= first_open) continue;
      const std::size_t off = std::size_t(o.j - j + g.size.j - 1) * std::size_t(wi) +
                              std::size_t(o.i - i + g.size.i - 1);
      const double step = dz * offset_inverse_distance_[off];
      double* t = tangents.data() + std::size_t(offset_sector_[off]) * std::size_t(nk);
      for (int k = first_open; k < k_end; ++k) {
        t[k] = std::max(t[k], double(o.top_k - k) * step);
      }
    }
    for (int k = 0; k < nk; ++k) {
      const NodeId id = g.id({i, j, k});
      if (k < first_open || map_.occupied(id)) {
        sky[id] = 0.0;
        continue;
      }
      for (int s = 0; s < kSectorCount; ++s) {
        node_tangents[std::size_t(s)] = tangents[std::size_t(s) * std::size_t(nk) + std::size_t(k)];
      }
      sky[id] = sky_view_from_tangents(node_tangents);
    }
  }
}

}  // namespace availability_detail

double sky_view_angle(const OccupancyMap& map, const Vec3& p) {
  using namespace availability_detail;
  const LatticeGeometry& g = map.geometry();
  const double same_column = 1e-9 * g.resolution.head<2>().minCoeff();
  std::array<double, kSectorCount> tangents;
  tangents.fill(0.0);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int top = top_non_ground_layer(map, i, j);
      if (top < 0) continue;
      const Vec3 c = g.position(NodeIndex{i, j, top});
      const double rise = c.z() - p.z();
      if (rise <= 0.0) continue;
      const double dx = c.x() - p.x();
      const double dy = c.y() - p.y();
      const double distance = std::hypot(dx, dy);
      if (distance <= same_column) return 0.0;  // overhead: 90 deg in every bearing
      double& best = tangents[std::size_t(bearing_sector(dx, dy))];
      best = std::max(best, rise / distance);
    }
  }
  return sky_view_from_tangents(tangents);
}

}  // namespace corridor
