#include "shell_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace corridor::city::detail {

Vec3 newell_normal(const std::vector<Vec3>& ring) {
  Vec3 n = Vec3::Zero();
  const std::size_t m = ring.size();
  for (std::size_t a = 0; a < m; ++a) {
    const Vec3& p = ring[a];
    const Vec3& q = ring[(a + 1) % m];
    n.x() += (p.y() - q.y()) * (p.z() + q.z());
    n.y() += (p.z() - q.z()) * (p.x() + q.x());
    n.z() += (p.x() - q.x()) * (p.y() + q.y());
  }
  return n;
}

namespace {

// Points closer than this (xy, metres) are one point.
constexpr double kPointTolerance_m = 1e-3;
// A point closer than this to an edge's interior splits the edge (a T-junction): real files
// have their junctions a few millimetres off the edge they split.
constexpr double kJunctionTolerance_m = 5e-3;
// A surface whose normal's z is below this share of its length is vertical (a wall).
constexpr double kVerticalShare = 1e-3;

using Key = std::pair<std::int64_t, std::int64_t>;
Key key_of(const Vec2& p) {
  return {std::llround(p.x() / kPointTolerance_m), std::llround(p.y() / kPointTolerance_m)};
}

}  // namespace

ShellClosure check_shell(const std::vector<CitySurface>& surfaces) {
  ShellClosure result;
  std::vector<Vec2> points;
  std::vector<std::pair<Vec2, Vec2>> edges;
  double z_min = std::numeric_limits<double>::infinity();
  auto add_ring = [&](const std::vector<Vec3>& ring) {
    for (std::size_t a = 0; a < ring.size(); ++a) {
      const Vec2 p = ring[a].head<2>();
      const Vec2 q = ring[(a + 1) % ring.size()].head<2>();
      z_min = std::min(z_min, ring[a].z());
      points.push_back(p);
      if (key_of(p) != key_of(q)) edges.emplace_back(p, q);
    }
  };
  // Only surfaces a vertical line can cross make the outline: a wall adds nothing to it (and a
  // wall a few millimetres off vertical would add edges that match nothing).
  for (const CitySurface& s : surfaces) {
    const Vec3 n = newell_normal(s.outer);
    const double norm = n.norm();
    if (norm == 0.0) continue;
    if (std::abs(n.z()) < kVerticalShare * norm) {
      result.has_walls = true;
      for (const Vec3& p : s.outer) z_min = std::min(z_min, p.z());
      continue;
    }
    add_ring(s.outer);
    for (const std::vector<Vec3>& ring : s.inner) add_ring(ring);
  }
  // Distinct points, sorted by x, so that the points near an edge are found by a range scan.
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return key_of(a) < key_of(b); });
  points.erase(std::unique(points.begin(), points.end(),
                           [](const Vec2& a, const Vec2& b) { return key_of(a) == key_of(b); }),
               points.end());
  struct Piece {
    Key a;
    Key b;
    double length_m;
    bool operator<(const Piece& o) const { return a != o.a ? a < o.a : b < o.b; }
  };
  std::vector<Piece> pieces;
  std::vector<std::pair<double, Vec2>> chain;
  for (const auto& [p, q] : edges) {
    const Vec2 d = q - p;
    const double len2 = d.squaredNorm();
    chain.clear();
    chain.emplace_back(0.0, p);
    const double x_lo = std::min(p.x(), q.x()) - kJunctionTolerance_m;
    const double x_hi = std::max(p.x(), q.x()) + kJunctionTolerance_m;
    auto it = std::lower_bound(points.begin(), points.end(), x_lo,
                               [](const Vec2& a, double x) { return a.x() < x; });
    for (; it != points.end() && it->x() <= x_hi; ++it) {
      const double t = (*it - p).dot(d) / len2;
      if (t <= 0.0 || t >= 1.0) continue;
      if ((p + t * d - *it).norm() >= kJunctionTolerance_m) continue;
      if (key_of(*it) == key_of(p) || key_of(*it) == key_of(q)) continue;
      chain.emplace_back(t, *it);
    }
    chain.emplace_back(1.0, q);
    std::sort(chain.begin(), chain.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t c = 0; c + 1 < chain.size(); ++c) {
      Key a = key_of(chain[c].second);
      Key b = key_of(chain[c + 1].second);
      if (a == b) continue;
      if (b < a) std::swap(a, b);
      pieces.push_back({a, b, (chain[c + 1].second - chain[c].second).norm()});
    }
  }
  std::sort(pieces.begin(), pieces.end());
  for (std::size_t a = 0; a < pieces.size();) {
    std::size_t b = a;
    while (b < pieces.size() && pieces[b].a == pieces[a].a && pieces[b].b == pieces[a].b) ++b;
    result.outline_length_m += pieces[a].length_m;
    if ((b - a) % 2 != 0) result.unmatched_length_m += pieces[a].length_m;
    a = b;
  }
  for (const CitySurface& s : surfaces) {
    const Vec3 n = newell_normal(s.outer);
    const double norm = n.norm();
    if (norm == 0.0 || std::abs(n.z()) < kVerticalShare * norm) continue;
    const bool at_bottom = std::all_of(s.outer.begin(), s.outer.end(),
                                       [&](const Vec3& v) { return v.z() <= z_min + 0.01; });
    if (at_bottom) result.has_floor = true;
  }
  return result;
}

}  // namespace corridor::city::detail
