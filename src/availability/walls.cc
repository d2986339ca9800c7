#include <algorithm>
#include <cmath>

#include "availability_detail.h"

namespace corridor::availability_detail {

bool face_preferred(const WallFace& a, const WallFace& b) {
  if (a.distance < 0.0) return false;
  if (b.distance < 0.0) return true;
  // Ranges and distances are products of small integers and half-integers with the resolution;
  // the slack only absorbs their rounding so that geometric ties are seen as ties.
  const double range_tol = 1e-9 * std::max(a.range_sq, b.range_sq);
  if (a.range_sq < b.range_sq - range_tol) return true;
  if (a.range_sq > b.range_sq + range_tol) return false;
  return a.distance < b.distance - 1e-9 * std::max(a.distance, b.distance);
}

namespace {

bool along_x(int q) { return q < 2; }
int normal_sign(int q) { return q % 2 == 0 ? 1 : -1; }

// Lattice index of (row, col) for normal q, and the sizes of those axes.
NodeIndex node_of(int q, int row, int col, int k) {
  return along_x(q) ? NodeIndex{row, col, k} : NodeIndex{col, row, k};
}
int rows(const LatticeGeometry& g, int q) { return along_x(q) ? g.size.i : g.size.j; }
int cols(const LatticeGeometry& g, int q) { return along_x(q) ? g.size.j : g.size.i; }

}  // namespace

WallFaceLayer::WallFaceLayer(const OccupancyMap& map, int k) : map_(map), k_(k) {
  const LatticeGeometry& g = map.geometry();
  for (int q = 0; q < 4; ++q) {
    const int nr = rows(g, q);
    const int nc = cols(g, q);
    std::vector<std::uint8_t>& face = face_[std::size_t(q)];
    std::vector<std::uint32_t>& prefix = prefix_[std::size_t(q)];
    face.assign(std::size_t(nr) * std::size_t(nc), 0);
    prefix.assign(std::size_t(nr) * std::size_t(nc + 1), 0);
    for (int r = 0; r < nr; ++r) {
      for (int c = 0; c < nc; ++c) {
        const NodeIndex owner = node_of(q, r, c, k);
        // A face exists where a building node's neighbour toward the normal is free; outside the
        // lattice counts as free (label() says so), which gives the map edge its faces.
        const bool exists = map.label(g.id(owner)) == Label::kBuilding &&
                            map.label(node_of(q, r + normal_sign(q), c, k)) == Label::kFree;
        face[std::size_t(r) * std::size_t(nc) + std::size_t(c)] = exists ? 1 : 0;
        const std::size_t p = std::size_t(r) * std::size_t(nc + 1) + std::size_t(c);
        prefix[p + 1] = prefix[p] + (exists ? 1u : 0u);
        face_count_ += exists ? 1 : 0;
      }
    }
  }
}

bool WallFaceLayer::has_face(int q, int row, int col) const {
  const int nc = cols(map_.geometry(), q);
  return face_[std::size_t(q)][std::size_t(row) * std::size_t(nc) + std::size_t(col)] != 0;
}

int WallFaceLayer::faces_in(int q, int row, int col_lo, int col_hi) const {
  const int nc = cols(map_.geometry(), q);
  const std::size_t base = std::size_t(row) * std::size_t(nc + 1);
  const std::vector<std::uint32_t>& prefix = prefix_[std::size_t(q)];
  return int(prefix[base + std::size_t(col_hi) + 1] - prefix[base + std::size_t(col_lo)]);
}

std::array<WallFace, 4> WallFaceLayer::nearest(const NodeIndex& n, double wall_range) const {
  const LatticeGeometry& g = map_.geometry();
  std::array<WallFace, 4> best;
  for (int q = 0; q < 4; ++q) {
    const int sign = normal_sign(q);
    const double res_n = along_x(q) ? g.resolution.x() : g.resolution.y();
    const double res_t = along_x(q) ? g.resolution.y() : g.resolution.x();
    const int here_row = along_x(q) ? n.i : n.j;
    const int here_col = along_x(q) ? n.j : n.i;
    const int nc = cols(g, q);
    const int max_b = int(std::min(std::floor(wall_range / res_t * (1.0 + 1e-12)), double(nc)));
    const int col_lo = std::max(here_col - max_b, 0);
    const int col_hi = std::min(here_col + max_b, nc - 1);
    WallFace& choice = best[std::size_t(q)];
    // The owner of a face in front of X sits `a` rows behind X (against the normal); its face is
    // half a resolution in front of it, so d = (a - 1/2) res_n > 0 for every a >= 1.
    for (int a = 1;; ++a) {
      const int row = here_row - sign * a;
      if (row < 0 || row >= rows(g, q)) break;
      const double d = (a - 0.5) * res_n;
      if (!(d < wall_range)) break;
      // Later rows only get farther: stop once even a face straight ahead cannot win.
      if (choice.distance >= 0.0 && d * d > choice.range_sq * (1.0 + 1e-9)) break;
      if (faces_in(q, row, col_lo, col_hi) == 0) continue;
      // Within a row d is fixed and the range grows with the lateral offset, so the first face
      // met going outward is the row's best; -m before +m keeps, of two mirror faces, the one
      // with the smaller coordinate along the wall.
      for (int m = 0; m <= max_b; ++m) {
        int col = here_col - m;
        if (col < col_lo || !has_face(q, row, col)) {
          col = here_col + m;
          if (m == 0 || col > col_hi || !has_face(q, row, col)) continue;
        }
        const WallFace candidate = wall_face(a, m, res_n, res_t, g.id(node_of(q, row, col, k_)));
        if (face_preferred(candidate, choice)) choice = candidate;
        break;
      }
    }
  }
  return best;
}

WallFace wall_face_seen_from(const LatticeGeometry& g, const NodeIndex& n, int q, NodeId building) {
  const NodeIndex b = g.index(building);
  const int a = normal_sign(q) * (along_x(q) ? n.i - b.i : n.j - b.j);
  const int m = std::abs(along_x(q) ? n.j - b.j : n.i - b.i);
  return wall_face(a, m, along_x(q) ? g.resolution.x() : g.resolution.y(),
                   along_x(q) ? g.resolution.y() : g.resolution.x(), building);
}

}  // namespace corridor::availability_detail
