// Helpers shared by the safety tests: eigenvalue bounds and the scan of the occupied nodes of a
// region of the lattice, row by row. Internal to the safety module.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor::safety_internal {

// True when the symmetric M (lower triangle read) is finite and positive definite: a Cholesky
// factorization succeeds with strictly positive pivots.
bool positive_definite(const Mat3& M);

// Rigorous tests of M against a ball, by a Cholesky factorization with a relative margin of 1e-9
// (far above its backward error), so a "true" is never an artefact of rounding:
// the ellipsoid of M lies strictly inside the ball of this radius (lambda_max(M) < radius^2) ...
bool shape_inside_ball(const Mat3& M, double radius);
// ... and the ball of this radius lies strictly inside the ellipsoid (radius^2 < lambda_min(M)).
bool ball_inside_shape(const Mat3& M, double radius);

// A cheap upper bound of the largest eigenvalue of a symmetric positive semidefinite 3 x 3
// matrix: the smaller of Gershgorin's and Wolkowicz-Styan's (mean + sqrt(2/3) |M - mean I|_F,
// exact when the two smaller eigenvalues are equal). +infinity for a non-finite M.
double lambda_max_upper_bound(const Mat3& M);

// Smallest eigenvalue of a symmetric 3 x 3 matrix (accurate, iterative; not for inner loops).
double lambda_min(const Mat3& M);

// The node nearest p, clamped into the lattice (p finite).
NodeIndex clamped_nearest(const LatticeGeometry& g, const Vec3& p);

// Index range of the nodes inside an axis-aligned box (metres, map frame), clipped to the
// lattice. `empty` when the box misses the lattice or is not finite. The box is padded by a hair
// (1e-9 of the resolution) so that a node on its boundary is never lost to rounding; scanning
// extra nodes never changes an answer.
struct IndexBox {
  int lo[3] = {0, 0, 0};
  int hi[3] = {-1, -1, -1};
  bool empty = true;
};
IndexBox index_box(const LatticeGeometry& g, const Vec3& box_min, const Vec3& box_max);

// An interval of x (metres, map frame) on one lattice row; empty when !(lo <= hi).
struct RowSpan {
  double lo = 0.0;
  double hi = -1.0;
};

// The occupied nodes as bits, each x row (j, k) padded to whole 64-bit words (row j + k size.j):
// the next occupied node of a row is a find-first-set over its words. An eighth of a byte a node,
// where a 4-byte next-occupied index per node answered the same in one look-up (issue 16); the
// scans below cover a few nodes per row, a word or two.
class OccupiedRows {
 public:
  explicit OccupiedRows(const OccupancyMap& map);
  // The x index of the first occupied node of row `row` in [i, limit] (limit < size.i), or
  // limit + 1 when there is none.
  std::uint32_t next(std::size_t row, std::uint32_t i, std::uint32_t limit) const {
    if (i > limit) return limit + 1;
    const std::uint64_t* words = bits_.data() + row * words_per_row_;
    std::size_t w = i >> 6;
    const std::size_t last_word = limit >> 6;
    std::uint64_t word = words[w] & (~std::uint64_t(0) << (i & 63));
    while (word == 0) {
      if (++w > last_word) return limit + 1;
      word = words[w];
    }
    const auto found = std::uint32_t(w * 64 + std::size_t(std::countr_zero(word)));
    return found <= limit ? found : limit + 1;
  }
  std::size_t bytes() const { return bits_.capacity() * sizeof(std::uint64_t); }

 private:
  std::size_t words_per_row_ = 0;
  std::vector<std::uint64_t> bits_;
};

// Calls visit(id, position) for every occupied node of the box whose x lies in
// row_span(y, z) (padded like the box), x fastest, until visit returns true; returns whether it
// did. A row without an occupied node in the box costs one search of its words in `occupied`;
// row_span is evaluated only for the other rows.
template <typename RowSpanOf, typename Visit>
bool find_occupied(const LatticeGeometry& g, const OccupiedRows& occupied, const IndexBox& box,
                   RowSpanOf&& row_span, Visit&& visit) {
  if (box.empty) return false;
  // Multiplying by the reciprocal may differ from dividing by an ulp: the pad, in index units,
  // covers it.
  const double inverse_resolution = 1.0 / g.resolution.x();
  constexpr double kPad = 1e-9;
  const std::uint32_t box_lo = std::uint32_t(box.lo[0]);
  const std::uint32_t box_hi = std::uint32_t(box.hi[0]);
  for (int k = box.lo[2]; k <= box.hi[2]; ++k) {
    const double z = g.origin.z() + k * g.resolution.z();
    for (int j = box.lo[1]; j <= box.hi[1]; ++j) {
      const std::size_t row_index = std::size_t(k) * std::size_t(g.size.j) + std::size_t(j);
      const std::uint32_t first = occupied.next(row_index, box_lo, box_hi);
      if (first > box_hi) continue;
      const NodeId row = g.id(NodeIndex{0, j, k});
      const double y = g.origin.y() + j * g.resolution.y();
      const RowSpan span = row_span(y, z);
      // Clip in floating point before converting, so that huge spans cannot overflow int.
      const double lo =
          std::max(std::ceil((span.lo - g.origin.x()) * inverse_resolution - kPad), double(box_lo));
      const double hi = std::min(std::floor((span.hi - g.origin.x()) * inverse_resolution + kPad),
                                 double(box_hi));
      if (!(lo <= hi)) continue;
      const std::uint32_t last = std::uint32_t(hi);
      std::uint32_t i = std::max(first, std::uint32_t(lo));
      if (i != first) i = occupied.next(row_index, i, last);
      while (i <= last) {
        const Vec3 x(g.origin.x() + i * g.resolution.x(), y, z);
        if (visit(row + i, x)) return true;
        i = occupied.next(row_index, i + 1, last);
      }
    }
  }
  return false;
}

// Squared distance from x to the segment [a, b].
inline double squared_distance_to_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((x - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (x - a - t * d).squaredNorm();
}

// The span of the row (y, z) inside the ball of the given centre and radius (empty if none).
inline RowSpan ball_row_span(const Vec3& centre, double radius, double y, double z) {
  const double dy = y - centre.y();
  const double dz = z - centre.z();
  const double rest = radius * radius - dy * dy - dz * dz;
  if (!(rest >= 0.0)) return {};
  const double half = std::sqrt(rest);
  return {centre.x() - half, centre.x() + half};
}

}  // namespace corridor::safety_internal
