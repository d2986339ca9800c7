#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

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
    for (int i = 0; i < g.size.i; ++i)
      top_non_ground_[g.column(i, j)] = top_non_ground_layer(map, i, j);
  }
  pyramid_.push_back(top_non_ground_);
  pyramid_width_.push_back(g.size.i);
  int width = g.size.i;
  int height = g.size.j;
  while (width > 1 || height > 1) {
    const int w = (width + 1) / 2;
    const int h = (height + 1) / 2;
    const std::vector<int>& below = pyramid_.back();
    std::vector<int> level(std::size_t(w) * std::size_t(h), -1);
    for (int tj = 0; tj < h; ++tj) {
      for (int ti = 0; ti < w; ++ti) {
        int top = -1;
        for (int cj = 2 * tj; cj < std::min(2 * tj + 2, height); ++cj) {
          for (int ci = 2 * ti; ci < std::min(2 * ti + 2, width); ++ci) {
            top = std::max(top, below[std::size_t(cj) * std::size_t(width) + std::size_t(ci)]);
          }
        }
        level[std::size_t(tj) * std::size_t(w) + std::size_t(ti)] = top;
      }
    }
    pyramid_.push_back(std::move(level));
    pyramid_width_.push_back(w);
    width = w;
    height = h;
  }
  highest_top_ = pyramid_.back().front();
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

bool SkyViewField::narrow_to_raisable_layers(int level, int ti, int tj, int i, int j, int& k_lo,
                                             int& k_hi, const std::vector<double>& tangents) const {
  const LatticeGeometry& g = map_.geometry();
  const int nk = g.size.k;
  const int i0 = ti << level, i1 = std::min((ti + 1) << level, g.size.i) - 1;
  const int j0 = tj << level, j1 = std::min((tj + 1) << level, g.size.j) - 1;
  if (i0 <= i && i <= i1 && j0 <= j && j <= j1) return true;  // the tile holds the node column
  const double gap_x = (i < i0 ? i0 - i : (i > i1 ? i - i1 : 0)) * g.resolution.x();
  const double gap_y = (j < j0 ? j0 - j : (j > j1 ? j - j1 : 0)) * g.resolution.y();
  // Every column of the tile is at least this far, and none is higher than its top: a tangent
  // it gives at layer k is at most (top - k) dz / nearest. The margin covers the roundings of
  // the exact tangents (a few ulps), so a tile is skipped only when it provably changes nothing.
  const double nearest = std::sqrt(gap_x * gap_x + gap_y * gap_y);
  const double step = g.resolution.z() / nearest * (1.0 + 1e-12);
  // The bearings of the tile's columns lie between those of its corners (the tile does not hold
  // the node column, so it spans less than a half turn), and bearing_sector keeps their order:
  // the corners' sectors bound the sectors of every column of the tile.
  const int wi = 2 * g.size.i - 1;
  const auto corner_sector = [&](int ci, int cj) {
    return int(offset_sector_[std::size_t(cj - j + g.size.j - 1) * std::size_t(wi) +
                              std::size_t(ci - i + g.size.i - 1)]);
  };
  const int first = corner_sector(i0, j0);
  int lo = 0, hi = 0;
  for (const int sector : {corner_sector(i1, j0), corner_sector(i0, j1), corner_sector(i1, j1)}) {
    int d = sector - first;
    if (d > kPlaneCount) d -= kSectorCount;
    if (d <= -kPlaneCount) d += kSectorCount;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const int s_lo = first + lo;
  const int s_hi = first + hi;
  const int top =
      pyramid_[std::size_t(level)]
              [std::size_t(tj) * std::size_t(pyramid_width_[std::size_t(level)]) + std::size_t(ti)];
  // The union over sectors of the layers the tile could still raise: per sector only the
  // layers outside the union found so far need a look (from the top down to its upper end,
  // from the bottom up to its lower end).
  int raisable_lo = k_hi, raisable_hi = k_lo;
  for (int s = s_lo; s <= std::min(s_hi, s_lo + kSectorCount - 1); ++s) {
    const int sector = ((s % kSectorCount) + kSectorCount) % kSectorCount;
    const double* t = tangents.data() + std::size_t(sector) * std::size_t(nk);
    for (int k = k_hi - 1; k >= std::max(raisable_hi, k_lo); --k) {
      if (double(top - k) * step > t[k]) {
        raisable_hi = k + 1;
        raisable_lo = std::min(raisable_lo, k);
        break;
      }
    }
    for (int k = k_lo; k < raisable_lo; ++k) {
      if (double(top - k) * step > t[k]) {
        raisable_lo = k;
        break;
      }
    }
    if (raisable_lo == k_lo && raisable_hi == k_hi) break;
  }
  k_lo = raisable_lo;
  k_hi = raisable_hi;
  return k_lo < k_hi;
}

void SkyViewField::raise_by_column(int ci, int cj, int i, int j, int k_lo, int k_hi,
                                   std::vector<double>& tangents) const {
  const LatticeGeometry& g = map_.geometry();
  const std::size_t off = std::size_t(cj - j + g.size.j - 1) * std::size_t(2 * g.size.i - 1) +
                          std::size_t(ci - i + g.size.i - 1);
  const int top = top_non_ground_[g.column(ci, cj)];
  const double step = g.resolution.z() * offset_inverse_distance_[off];
  double* t = tangents.data() + std::size_t(offset_sector_[off]) * std::size_t(g.size.k);
  for (int k = k_lo; k < k_hi; ++k) t[k] = std::max(t[k], double(top - k) * step);
}

template <class Visit>
void SkyViewField::for_each_child(int level, int ti, int tj, int i, int j, Visit visit) const {
  const int below = level - 1;
  const int width = pyramid_width_[std::size_t(below)];
  const int rows = int(pyramid_[std::size_t(below)].size()) / width;
  for (int cj = 2 * tj; cj < std::min(2 * tj + 2, rows); ++cj) {
    for (int ci = 2 * ti; ci < std::min(2 * ti + 2, width); ++ci) {
      const std::int64_t ci0 = std::int64_t(ci) << below, cj0 = std::int64_t(cj) << below;
      const std::int64_t ci1 = ci0 + (std::int64_t(1) << below) - 1;
      const std::int64_t cj1 = cj0 + (std::int64_t(1) << below) - 1;
      visit(ci, cj, i < ci0 ? ci0 - i : (i > ci1 ? i - ci1 : 0),
            j < cj0 ? cj0 - j : (j > cj1 ? j - cj1 : 0));
    }
  }
}

bool SkyViewField::open_tile(int level, int ti, int tj, int i, int j, int& k_lo, int& k_hi,
                             std::vector<double>& tangents) const {
  // Only layers below a column's top see it above the horizon (elevation grows with height, so
  // the column's top node is its highest elevation at any distance).
  const int top =
      pyramid_[std::size_t(level)]
              [std::size_t(tj) * std::size_t(pyramid_width_[std::size_t(level)]) + std::size_t(ti)];
  k_hi = std::min(top, k_hi);
  if (k_hi <= k_lo) return false;
  if (level == 0) {
    // The own column is at or below the horizon.
    if (ti != i || tj != j) raise_by_column(ti, tj, i, j, k_lo, k_hi, tangents);
    return false;
  }
  return narrow_to_raisable_layers(level, ti, tj, i, j, k_lo, k_hi, tangents);
}

void SkyViewField::compute_row(int j, std::span<double> row, const StopCondition* stop) const {
  const LatticeGeometry& g = map_.geometry();
  const int nk = g.size.k;
  const int top_level = int(pyramid_.size()) - 1;
  // tangents[s * nk + k]: layers contiguous, so that one obstacle column updates every layer of
  // a node column in a tight loop after a single look-up of its bearing and distance.
  std::vector<double> tangents(std::size_t(kSectorCount) * std::size_t(nk));
  std::array<double, kSectorCount> node_tangents;
  // A tile to visit and the layers [k_lo, k_hi) its columns may still raise: a layer that a
  // tile cannot raise its children cannot either (their bound is at most the tile's, and the
  // tangents only grow).
  struct Tile {
    int level, ti, tj, k_lo, k_hi;
  };
  std::vector<Tile> stack;
  for (int i = 0; i < g.size.i; ++i) {
    // One column costs a walk of the pyramid of column tops.
    if (stop_requested(stop, "availability maps (GPS sky view)")) return;
    // An obstacle straight overhead (horizontal distance 0) is at 90 deg in every bearing: no sky
    // at all. One below in the own column is below the horizon and does not count.
    const int own_top = top_non_ground_[g.column(i, j)];
    const int first_open = std::max(own_top + 1, 0);
    if (first_open >= nk) {
      for (int k = 0; k < nk; ++k)
        row[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)] = 0.0;
      continue;
    }
    std::fill(tangents.begin(), tangents.end(), 0.0);
    // Depth first, the nearest child on top: the tangents of the surroundings are found first,
    // so that far tiles are skipped whole.
    stack.assign(1, Tile{top_level, 0, 0, first_open, nk});
    while (!stack.empty()) {
      const Tile tile = stack.back();
      stack.pop_back();
      int k_lo = tile.k_lo;
      int k_hi = tile.k_hi;
      if (!open_tile(tile.level, tile.ti, tile.tj, i, j, k_lo, k_hi, tangents)) continue;
      const int level = tile.level - 1;
      std::array<std::pair<std::int64_t, Tile>, 4> children;
      int count = 0;
      for_each_child(
          tile.level, tile.ti, tile.tj, i, j,
          [&](int ci, int cj, std::int64_t gx, std::int64_t gy) {
            children[std::size_t(count++)] = {gx * gx + gy * gy, Tile{level, ci, cj, k_lo, k_hi}};
          });
      // Farthest first onto the stack (at most 4: an insertion sort by distance).
      for (int c = 1; c < count; ++c) {
        for (int d = c;
             d > 0 && children[std::size_t(d - 1)].first < children[std::size_t(d)].first; --d) {
          std::swap(children[std::size_t(d - 1)], children[std::size_t(d)]);
        }
      }
      for (int c = 0; c < count; ++c) stack.push_back(children[std::size_t(c)].second);
    }
    for (int k = 0; k < nk; ++k) {
      const NodeId id = g.id({i, j, k});
      double& sky = row[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)];
      if (k < first_open || map_.occupied(id)) {
        sky = 0.0;
        continue;
      }
      for (int s = 0; s < kSectorCount; ++s) {
        node_tangents[std::size_t(s)] = tangents[std::size_t(s) * std::size_t(nk) + std::size_t(k)];
      }
      sky = sky_view_from_tangents(node_tangents);
    }
  }
}

void SkyViewField::visit_at_once(int level, int ti, int tj, int i, int j, int k_lo, int k_hi,
                                 std::vector<double>& tangents) const {
  if (!open_tile(level, ti, tj, i, j, k_lo, k_hi, tangents)) return;
  for_each_child(level, ti, tj, i, j, [&](int ci, int cj, std::int64_t, std::int64_t) {
    visit_at_once(level - 1, ci, cj, i, j, k_lo, k_hi, tangents);
  });
}

void SkyViewField::decide_row(int j, double threshold_rad, std::span<SkyViewBounds> row,
                              const StopCondition* stop) const {
  const LatticeGeometry& g = map_.geometry();
  const int nk = g.size.k;
  const double dz = g.resolution.z();
  const int top_level = int(pyramid_.size()) - 1;
  // The roundings of an angle from tangents (a few ulps of pi) are far below this margin, so a
  // bound past the threshold by more than it puts the field's double on the same side.
  constexpr double kMargin = 1e-9;
  const double first_check = 2.0 * std::min(g.resolution.x(), g.resolution.y());
  std::vector<double> tangents(std::size_t(kSectorCount) * std::size_t(nk));
  // Per layer of the column: 0 still open, 1 decided (bounds written), 2 nothing to decide.
  std::vector<std::uint8_t> state(static_cast<std::size_t>(nk));
  std::array<double, kSectorCount> found;
  std::array<double, kSectorCount> raised;
  struct Tile {
    double distance_sq;  // m^2, from the node column to the tile's nearest column
    int level, ti, tj, k_lo, k_hi;
  };
  const auto farther = [](const Tile& a, const Tile& b) { return a.distance_sq > b.distance_sq; };
  std::vector<Tile> heap;
  const auto at = [&](int i, int k) -> SkyViewBounds& {
    return row[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)];
  };
  for (int i = 0; i < g.size.i; ++i) {
    if (stop_requested(stop, "availability maps (GPS sky view)")) return;
    const int own_top = top_non_ground_[g.column(i, j)];
    const int first_open = std::max(own_top + 1, 0);
    // Layers under the own column's top, and occupied ones, have no sky; layers at or above the
    // highest top of the map see no column above the horizon: both are known without a walk.
    int lo = nk, hi = first_open;
    for (int k = 0; k < nk; ++k) {
      if (k < first_open || map_.occupied(g.id({i, j, k}))) {
        at(i, k) = SkyViewBounds{0.0, 0.0};
        state[std::size_t(k)] = 2;
      } else if (k >= highest_top_) {
        state[std::size_t(k)] = 2;  // exact: pi, written below from the zero tangents
      } else {
        state[std::size_t(k)] = 0;
        lo = std::min(lo, k);
        hi = k + 1;
      }
    }
    std::fill(tangents.begin(), tangents.end(), 0.0);
    heap.clear();
    if (lo < hi) heap.push_back(Tile{0.0, top_level, 0, 0, lo, hi});
    double next_check = first_check;
    while (!heap.empty() && lo < hi) {
      std::pop_heap(heap.begin(), heap.end(), farther);
      const Tile tile = heap.back();
      heap.pop_back();
      if (tile.distance_sq >= next_check * next_check) {
        // Every column not visited yet is at least `reach` away: at layer k it rises at most
        // (highest_top_ - k) dz / reach over the horizon, in any sector (the roundings of the
        // tangents are covered as in narrow_to_raisable_layers).
        const double reach = std::sqrt(tile.distance_sq);
        for (int k = lo; k < hi; ++k) {
          if (state[std::size_t(k)] != 0) continue;
          const double bound = double(highest_top_ - k) * dz / reach * (1.0 + 1e-12);
          for (int s = 0; s < kSectorCount; ++s) {
            found[std::size_t(s)] = tangents[std::size_t(s) * std::size_t(nk) + std::size_t(k)];
            raised[std::size_t(s)] = std::max(found[std::size_t(s)], bound);
          }
          // The angle only falls as tangents grow: the found tangents give an upper bound, the
          // raised ones a lower bound.
          const double upper = sky_view_from_tangents(found);
          if (upper > threshold_rad - kMargin) {
            const double lower = sky_view_from_tangents(raised);
            if (lower <= threshold_rad + kMargin) continue;  // not decided yet
            at(i, k) = SkyViewBounds{lower - kMargin, std::min(upper + kMargin, std::numbers::pi)};
          } else {
            const double lower = sky_view_from_tangents(raised);
            at(i, k) = SkyViewBounds{std::max(lower - kMargin, 0.0), upper + kMargin};
          }
          state[std::size_t(k)] = 1;
        }
        while (lo < hi && state[std::size_t(lo)] != 0) ++lo;
        while (hi > lo && state[std::size_t(hi) - 1] != 0) --hi;
        next_check = 1.25 * reach;
      }
      int k_lo = std::max(tile.k_lo, lo);
      int k_hi = std::min(tile.k_hi, hi);
      if (!open_tile(tile.level, tile.ti, tile.tj, i, j, k_lo, k_hi, tangents)) continue;
      const int level = tile.level - 1;
      for_each_child(tile.level, tile.ti, tile.tj, i, j,
                     [&](int ci, int cj, std::int64_t gx, std::int64_t gy) {
                       if (level <= kVisitedAtOnce) {
                         // Small tiles are walked at once, depth first, rather than queued:
                         // visiting a column early leaves the bound on the unvisited ones valid,
                         // and saves the heap most of its entries.
                         visit_at_once(level, ci, cj, i, j, k_lo, k_hi, tangents);
                         return;
                       }
                       const double x = double(gx) * g.resolution.x();
                       const double y = double(gy) * g.resolution.y();
                       heap.push_back(Tile{x * x + y * y, level, ci, cj, k_lo, k_hi});
                       std::push_heap(heap.begin(), heap.end(), farther);
                     });
    }
    // What the walk did not decide it finished: those tangents are the field's, bit for bit
    // (every column that could raise one of them was visited), and so is the angle.
    for (int k = 0; k < nk; ++k) {
      if (state[std::size_t(k)] == 1 || k < first_open || map_.occupied(g.id({i, j, k}))) {
        continue;
      }
      for (int s = 0; s < kSectorCount; ++s) {
        found[std::size_t(s)] = tangents[std::size_t(s) * std::size_t(nk) + std::size_t(k)];
      }
      const double sky = sky_view_from_tangents(found);
      at(i, k) = SkyViewBounds{sky, sky};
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
