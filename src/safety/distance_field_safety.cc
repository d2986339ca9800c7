#include "corridor/safety/safety.h"

// DistanceFieldSafetyTest of safety.h.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "safety_internal.h"

namespace corridor {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Relative slack on a stored clearance: it absorbs the rounding of the transform's envelope
// arithmetic (~1e-10 relative), so that clearance_at stays a lower bound.
constexpr double kClearanceSlack = 1e-6;

// One-dimensional squared distance transform (Felzenszwalb and Huttenlocher, "Distance
// transforms of sampled functions", 2012): d(q) = min_s ((q - s) h)^2 + f(s) over the n samples
// at spacing h, by the lower envelope of the parabolas rooted at the finite samples. f = +inf
// marks "no site". Work arrays: v (n ints), z (n + 1 doubles).
void squared_distance_transform_1d(const double* f, int n, double h, double* d, int* v, double* z) {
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
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    const double pq = q * h;
    while (z[j + 1] < pq) ++j;
    const double offset = pq - v[j] * h;
    d[q] = offset * offset + f[v[j]];
  }
}

// The float at or below x: a stored clearance never exceeds the computed one.
float round_down(double x) {
  float value = float(x);
  if (double(value) > x) value = std::nextafter(value, -std::numeric_limits<float>::infinity());
  return value;
}

}  // namespace

DistanceFieldSafetyTest::DistanceFieldSafetyTest(const OccupancyMap& map, const StopCondition* stop)
    : map_(map),
      cell_half_extent_(map.occupied_cell_half_extent()),
      exact_(map, /*widen_for_cells=*/false),
      clearance_(map.geometry().node_count()) {
  const LatticeGeometry& g = map.geometry();
  const int size[3] = {g.size.i, g.size.j, g.size.k};
  const std::size_t stride[3] = {1, std::size_t(g.size.i), std::size_t(g.size.i) * g.size.j};
  std::vector<double> squared(g.node_count());
  for (std::size_t id = 0; id < squared.size(); ++id) {
    squared[id] = map.occupied(NodeId(id)) ? 0.0 : kInfinity;
  }
  const std::size_t longest = std::size_t(std::max({size[0], size[1], size[2]}));
  std::vector<double> line(longest);
  std::vector<double> out(longest);
  std::vector<double> z(longest + 1);
  std::vector<int> v(longest);
  // Separable: the squared Euclidean distance is the sum of per-axis squared offsets, so three
  // 1-D transforms, one per axis, give the exact 3-D transform.
  for (int axis = 0; axis < 3; ++axis) {
    const int other1 = (axis + 1) % 3;
    const int other2 = (axis + 2) % 3;
    for (int b = 0; b < size[other2]; ++b) {
      if (stop_requested(stop, "distance field")) return;
      for (int a = 0; a < size[other1]; ++a) {
        const std::size_t start = std::size_t(a) * stride[other1] + std::size_t(b) * stride[other2];
        for (int q = 0; q < size[axis]; ++q) {
          line[q] = squared[start + std::size_t(q) * stride[axis]];
        }
        squared_distance_transform_1d(line.data(), size[axis], g.resolution(axis), out.data(),
                                      v.data(), z.data());
        for (int q = 0; q < size[axis]; ++q) {
          squared[start + std::size_t(q) * stride[axis]] = out[q];
        }
      }
    }
  }
  for (std::size_t id = 0; id < squared.size(); ++id) {
    clearance_[id] = round_down(std::sqrt(squared[id]));
  }
}

namespace {

// The clearance stored at the node nearest p and the distance from p to that node: by the
// triangle inequality the clearance at p is within `offset` of the node's.
struct NearestClearance {
  double node = 0.0;
  double offset = 0.0;
};

NearestClearance nearest_clearance(const LatticeGeometry& g, const std::vector<float>& clearance,
                                   const Vec3& p) {
  const NodeIndex n = safety_internal::clamped_nearest(g, p);
  return {double(clearance[g.id(n)]), (p - g.position(n)).norm()};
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
  return lower_bound(nearest_clearance(map_.geometry(), clearance_, p));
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
  return upper_bound(nearest_clearance(map_.geometry(), clearance_, p));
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
    const NearestClearance nearest = nearest_clearance(map_.geometry(), clearance_, c);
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
