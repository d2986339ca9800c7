#include "corridor/problem/city_map.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace corridor {

bool inside_polygon(const std::vector<Vec2>& polygon, const Vec2& p) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const Vec2& u = polygon[a];
    const Vec2& v = polygon[b];
    // On an edge: inside (a node on the fence of a no-fly zone is in it).
    const Vec2 e = v - u;
    const Vec2 w = p - u;
    const double cross = e.x() * w.y() - e.y() * w.x();
    if (std::abs(cross) <= 1e-9 * std::max(1.0, e.norm()) && w.dot(e) >= 0.0 &&
        w.dot(e) <= e.squaredNorm()) {
      return true;
    }
    if ((u.y() > p.y()) != (v.y() > p.y()) &&
        p.x() < u.x() + (p.y() - u.y()) * (v.x() - u.x()) / (v.y() - u.y())) {
      inside = !inside;
    }
  }
  return inside;
}

namespace {

double limit_z(const HeightLimit& h, double terrain) {
  return h.above_ground ? terrain + h.z : h.z;
}

}  // namespace

void apply_airspace_limits(OccupancyMap& map, const AirspaceLimits& limits) {
  if (limits.empty()) return;
  const LatticeGeometry& g = map.geometry();
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      double terrain = map.terrain_elevation(i, j);
      if (!std::isfinite(terrain)) terrain = g.origin.z();
      const Vec2 xy = g.position(NodeIndex{i, j, 0}).head<2>();
      std::vector<std::pair<double, double>> blocked;  // closed z intervals
      if (limits.ceiling) {
        blocked.emplace_back(std::nextafter(limit_z(*limits.ceiling, terrain), HUGE_VAL), HUGE_VAL);
      }
      if (limits.floor) {
        blocked.emplace_back(-HUGE_VAL, std::nextafter(limit_z(*limits.floor, terrain), -HUGE_VAL));
      }
      for (const NoFlyZone& zone : limits.no_fly) {
        if (inside_polygon(zone.polygon, xy)) {
          blocked.emplace_back(limit_z(zone.bottom, terrain), limit_z(zone.top, terrain));
        }
      }
      if (blocked.empty()) continue;
      for (int k = 0; k < g.size.k; ++k) {
        const NodeId id = g.id({i, j, k});
        if (map.label(id) != Label::kFree) continue;
        const double z = g.origin.z() + k * g.resolution.z();
        for (const auto& [lo, hi] : blocked) {
          if (z >= lo && z <= hi) {
            map.set_label(id, Label::kOther);
            break;
          }
        }
      }
    }
  }
}

}  // namespace corridor
