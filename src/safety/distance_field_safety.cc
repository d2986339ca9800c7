#include "corridor/safety/safety.h"

// DistanceFieldSafetyTest of safety.h.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "safety_internal.h"

namespace corridor {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Relative slack on a stored clearance: it absorbs the rounding of the transform's envelope
// arithmetic (~1e-10 relative), so that clearance_at stays a lower bound.
constexpr double kClearanceSlack = 1e-6;

// The value of the parabola rooted at `site` (value f_site there) at sample q, spacing h. The
// transform below and the reconstruction of its results from their sites (the in-place field)
// both evaluate it here, so a reconstructed value has the transform's bits.
inline double parabola(int q, int site, double h, double f_site) {
  const double offset = q * h - site * h;
  return offset * offset + f_site;
}

// One-dimensional squared distance transform (Felzenszwalb and Huttenlocher, "Distance
// transforms of sampled functions", 2012): d(q) = min_s ((q - s) h)^2 + f(s) over the n samples
// at spacing h, by the lower envelope of the parabolas rooted at the finite samples. f = +inf
// marks "no site". Work arrays: v (n ints), z (n + 1 doubles). `from` (optional) receives the
// site of each sample's minimum (-1 when there is no site at all).
void squared_distance_transform_1d(const double* f, int n, double h, double* d, int* v, double* z,
                                   int* from = nullptr) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInfinity) continue;
    const double pq = q * h;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInfinity;
      z[1] = kInfinity;
      continue;
    }
    // Where the parabola of q overtakes the parabola of v[k]: finite, and z[0] = -inf, so the
    // loop stops at k >= 0.
    const auto crossing = [&](int site) {
      const double pv = site * h;
      return ((f[q] + pq * pq) - (f[site] + pv * pv)) / (2.0 * (pq - pv));
    };
    double s = crossing(v[k]);
    while (s <= z[k]) {
      --k;
      s = crossing(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInfinity;
  }
  if (k < 0) {
    std::fill(d, d + n, kInfinity);
    if (from != nullptr) std::fill(from, from + n, -1);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    const double pq = q * h;
    while (z[j + 1] < pq) ++j;
    d[q] = parabola(q, v[j], h, f[v[j]]);
    if (from != nullptr) from[q] = v[j];
  }
}

// The float at or below x: a stored clearance never exceeds the computed one.
float round_down(double x) {
  float value = float(x);
  if (double(value) > x) value = std::nextafter(value, -std::numeric_limits<float>::infinity());
  return value;
}

// The site of a node after the transforms along x and y of its layer: the y index s of the row
// whose value won, and the x index of that row's site, packed (x in the low half); kNoSite when
// the layer has no occupied node. From it the node's squared distance in its layer is rebuilt
// with the transform's own arithmetic (parabola), so storing 4 bytes a node (or 8 for rows
// longer than 65 535 nodes) instead of an 8-byte squared distance changes no bit of the field.
template <class Packed>
struct LayerSite {
  static constexpr int kBits = int(sizeof(Packed)) * 4;
  static constexpr Packed kNoSite = ~Packed(0);
  static Packed pack(int x, int y) { return Packed(Packed(y) << kBits) | Packed(x); }
  static double squared(Packed p, int i, int j, const Vec3& resolution) {
    if (p == kNoSite) return kInfinity;
    const int x = int(p & ((Packed(1) << kBits) - 1));
    const int y = int(p >> kBits);
    return parabola(j, y, resolution.y(), parabola(i, x, resolution.x(), 0.0));
  }
};

// The exact transform of the occupied nodes, separable (x, then y, then z, as three 1-D
// transforms), written as float bits into `clearance_bits` (rounded down). The x and y passes run
// one layer at a time and leave each node's LayerSite in `sites`; the z pass rebuilds a column's
// squared distances from them and writes the column's clearances. With Packed = uint32_t,
// `sites` may be `clearance_bits` itself: a column is read whole before it is written, and the
// field then needs no memory beyond itself. False when `stop` ended it.
template <class Packed>
bool transform_in_layers(const OccupancyMap& map, Packed* sites, std::uint32_t* clearance_bits,
                         const StopCondition* stop) {
  using Site = LayerSite<Packed>;
  const LatticeGeometry& g = map.geometry();
  const int ni = g.size.i, nj = g.size.j, nk = g.size.k;
  const std::size_t layer_nodes = g.column_count();
  const std::size_t longest = std::size_t(std::max({ni, nj, nk}));
  std::vector<double> line(longest), out(longest), z(longest + 1);
  std::vector<int> v(longest), from(longest);
  std::vector<double> along_x(layer_nodes);  // the layer after the x pass
  std::vector<int> site_x(layer_nodes);      // its sites' x index
  for (int k = 0; k < nk; ++k) {
    if (stop_requested(stop, "distance field")) return false;
    const std::size_t layer = layer_nodes * std::size_t(k);
    for (int j = 0; j < nj; ++j) {
      const std::size_t row = std::size_t(j) * std::size_t(ni);
      for (int i = 0; i < ni; ++i) {
        line[std::size_t(i)] = map.occupied(NodeId(layer + row + std::size_t(i))) ? 0.0 : kInfinity;
      }
      squared_distance_transform_1d(line.data(), ni, g.resolution.x(), along_x.data() + row,
                                    v.data(), z.data(), site_x.data() + row);
    }
    for (int i = 0; i < ni; ++i) {
      for (int j = 0; j < nj; ++j) {
        line[std::size_t(j)] = along_x[std::size_t(j) * std::size_t(ni) + std::size_t(i)];
      }
      squared_distance_transform_1d(line.data(), nj, g.resolution.y(), out.data(), v.data(),
                                    z.data(), from.data());
      for (int j = 0; j < nj; ++j) {
        const int y = from[std::size_t(j)];
        sites[layer + std::size_t(j) * std::size_t(ni) + std::size_t(i)] =
            y < 0 ? Site::kNoSite
                  : Site::pack(site_x[std::size_t(y) * std::size_t(ni) + std::size_t(i)], y);
      }
    }
  }
  for (int j = 0; j < nj; ++j) {
    if (stop_requested(stop, "distance field")) return false;
    for (int i = 0; i < ni; ++i) {
      const std::size_t column = std::size_t(j) * std::size_t(ni) + std::size_t(i);
      for (int k = 0; k < nk; ++k) {
        line[std::size_t(k)] =
            Site::squared(sites[column + layer_nodes * std::size_t(k)], i, j, g.resolution);
      }
      squared_distance_transform_1d(line.data(), nk, g.resolution.z(), out.data(), v.data(),
                                    z.data());
      for (int k = 0; k < nk; ++k) {
        clearance_bits[column + layer_nodes * std::size_t(k)] =
            std::bit_cast<std::uint32_t>(round_down(std::sqrt(out[std::size_t(k)])));
      }
    }
  }
  return true;
}

}  // namespace

DistanceFieldSafetyTest::DistanceFieldSafetyTest(const OccupancyMap& map, const StopCondition* stop)
    : map_(map),
      cell_half_extent_(map.occupied_cell_half_extent()),
      exact_(map, /*widen_for_cells=*/false),
      clearance_bits_(map.geometry().node_count()) {
  const LatticeGeometry& g = map.geometry();
  bool done = false;
  if (g.size.i <= 0xffff && g.size.j <= 0xffff) {
    // Indices below 65 535 in both halves: kNoSite (both 0xffff) is no real site.
    done = transform_in_layers<std::uint32_t>(map, clearance_bits_.data(), clearance_bits_.data(),
                                              stop);
  } else {
    std::vector<std::uint64_t> sites(g.node_count());
    done = transform_in_layers<std::uint64_t>(map, sites.data(), clearance_bits_.data(), stop);
  }
  // A stopped field proves nothing safe (clearance 0 everywhere); the caller must not plan with it.
  if (!done) std::fill(clearance_bits_.begin(), clearance_bits_.end(), std::uint32_t(0));
}

namespace {

// The clearance stored at the node nearest p and the distance from p to that node: by the
// triangle inequality the clearance at p is within `offset` of the node's.
struct NearestClearance {
  double node = 0.0;
  double offset = 0.0;
};

NearestClearance nearest_clearance(const LatticeGeometry& g,
                                   const std::vector<std::uint32_t>& clearance_bits,
                                   const Vec3& p) {
  const NodeIndex n = safety_internal::clamped_nearest(g, p);
  return {double(std::bit_cast<float>(clearance_bits[g.id(n)])), (p - g.position(n)).norm()};
}

double lower_bound(const NearestClearance& c) {
  return c.node * (1.0 - kClearanceSlack) - c.offset;
}

double upper_bound(const NearestClearance& c) {
  return c.node * (1.0 + kClearanceSlack) + c.offset;
}

}  // namespace

double DistanceFieldSafetyTest::clearance_at(const Vec3& p) const {
  if (!p.allFinite()) return -kInfinity;
  return lower_bound(nearest_clearance(map_.geometry(), clearance_bits_, p));
}

double DistanceFieldSafetyTest::segment_clearance(const Vec3& a, const Vec3& b) const {
  if (!a.allFinite() || !b.allFinite()) return -kInfinity;
  const double length = (b - a).norm();
  // Every look-up costs about as much as the bound saves on a lattice edge, so a neighbour edge
  // uses its ends only; long (smoothed) edges are sampled. Capped so that an absurd segment
  // cannot stall the planner: a coarser sampling is only less tight, never wrong.
  const double spacing = 2.0 * map_.geometry().resolution.maxCoeff();
  const int pieces = int(std::clamp(std::ceil(length / spacing), 1.0, 4096.0));
  const double h = length / pieces;
  double bound = kInfinity;
  double previous = clearance_at(a);
  for (int s = 1; s <= pieces; ++s) {
    const double current = clearance_at(a + (double(s) / pieces) * (b - a));
    const double pair = std::abs(previous - current) <= h ? 0.5 * (previous + current - h)
                                                          : std::max(previous, current) - h;
    bound = std::min(bound, pair);
    previous = current;
  }
  return bound;
}

double DistanceFieldSafetyTest::clearance_upper_at(const Vec3& p) const {
  if (!p.allFinite()) return kInfinity;
  return upper_bound(nearest_clearance(map_.geometry(), clearance_bits_, p));
}

namespace {

bool has_cells(const Vec3& h) { return h.maxCoeff() > 0.0; }

// Both ends of an edge widened with one p (safety.h: the widening then commutes with the
// interpolation of the swept test).
std::pair<Mat3, Mat3> widened_edge(const Mat3& M_a, const Mat3& M_b, const Vec3& h) {
  if (!has_cells(h)) return {M_a, M_b};
  const double p = cell_trace_optimal_p(0.5 * (M_a + M_b), h);
  return {cell_widened_shape(M_a, h, p), cell_widened_shape(M_b, h, p)};
}

}  // namespace

bool DistanceFieldSafetyTest::certainly_posable(const Vec3& c, const Mat3& shape) const {
  const Mat3 M = cell_widened_pose(shape, cell_half_extent_);
  // The ellipsoid lies strictly inside the ball of radius clearance about c, so even a node on
  // the ellipsoid's (inclusive) boundary would be closer than the nearest occupied node.
  return safety_internal::positive_definite(M) &&
         safety_internal::shape_inside_ball(M, clearance_at(c));
}

bool DistanceFieldSafetyTest::certainly_not_posable(const Vec3& c, const Mat3& shape) const {
  const Mat3 M = cell_widened_pose(shape, cell_half_extent_);
  // The nearest occupied node is within the ball of radius clearance_upper_at(c), which lies
  // strictly inside the ellipsoid.
  return safety_internal::ball_inside_shape(M, clearance_upper_at(c));
}

bool DistanceFieldSafetyTest::certainly_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                                    const Mat3& M_b) const {
  if (!has_cells(cell_half_extent_)) return raw_certainly_sweep_clear(a, M_a, b, M_b);
  const auto [W_a, W_b] = widened_edge(M_a, M_b, cell_half_extent_);
  return raw_certainly_sweep_clear(a, W_a, b, W_b);
}

bool DistanceFieldSafetyTest::raw_certainly_sweep_clear(const Vec3& a, const Mat3& M_a,
                                                        const Vec3& b, const Mat3& M_b) const {
  if (!safety_internal::positive_definite(M_a) || !safety_internal::positive_definite(M_b)) {
    return false;
  }
  // lambda_max is convex in M, so lambda_max(M(t)) <= max of the endpoints' for every t, and
  // every ellipsoid of the edge lies within that radius of the segment.
  const double clearance = segment_clearance(a, b);
  return safety_internal::shape_inside_ball(M_a, clearance) &&
         safety_internal::shape_inside_ball(M_b, clearance);
}

bool DistanceFieldSafetyTest::posable(const Vec3& c, const Mat3& M) const {
  if (!has_cells(cell_half_extent_)) return raw_posable(c, M);
  return raw_posable(c, cell_widened_pose(M, cell_half_extent_));
}

bool DistanceFieldSafetyTest::raw_posable(const Vec3& c, const Mat3& M) const {
  // certainly_posable and certainly_not_posable, sharing the look-up of the nearest node.
  if (c.allFinite() && safety_internal::positive_definite(M)) {
    const NearestClearance nearest = nearest_clearance(map_.geometry(), clearance_bits_, c);
    if (safety_internal::shape_inside_ball(M, lower_bound(nearest))) return true;
    if (safety_internal::ball_inside_shape(M, upper_bound(nearest))) return false;
  }
  return exact_.posable(c, M);
}

bool DistanceFieldSafetyTest::sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                          const Mat3& M_b) const {
  if (!has_cells(cell_half_extent_)) return raw_sweep_clear(a, M_a, b, M_b);
  const auto [W_a, W_b] = widened_edge(M_a, M_b, cell_half_extent_);
  return raw_sweep_clear(a, W_a, b, W_b);
}

bool DistanceFieldSafetyTest::raw_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                              const Mat3& M_b) const {
  // No fast rejection here: the callers have usually checked both ends already, and an interior
  // hit that the field could prove is rare, so trying would cost more than it saves.
  return raw_certainly_sweep_clear(a, M_a, b, M_b) || exact_.sweep_clear(a, M_a, b, M_b);
}

bool DistanceFieldSafetyTest::traversable(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                          const Mat3& M_b) const {
  return posable(a, M_a) && posable(b, M_b) && sweep_clear(a, M_a, b, M_b);
}

}  // namespace corridor
