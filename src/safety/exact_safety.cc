#include "corridor/safety/safety.h"

// ExactSafetyTest of safety.h.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "safety_internal.h"

namespace corridor {

using safety_internal::find_occupied;
using safety_internal::index_box;
using safety_internal::IndexBox;

namespace {

// q(d) = d^T M^-1 d = |L^-1 d|^2 with L the Cholesky factor of M, by forward substitution. It
// divides by the pivots rather than multiplying by their reciprocals so that a node exactly on
// the boundary of an axis-aligned ellipsoid gets q = 1 exactly whenever the numbers allow: the
// boundary is inclusive.
class QuadraticForm {
 public:
  explicit QuadraticForm(const Mat3& M) {
    if (!safety_internal::positive_definite(M)) return;
    l00_ = std::sqrt(M(0, 0));
    l10_ = M(1, 0) / l00_;
    l20_ = M(2, 0) / l00_;
    l11_ = std::sqrt(M(1, 1) - l10_ * l10_);
    l21_ = (M(2, 1) - l20_ * l10_) / l11_;
    l22_ = std::sqrt(M(2, 2) - l20_ * l20_ - l21_ * l21_);
    valid_ = true;
  }
  bool valid() const { return valid_; }
  double operator()(const Vec3& d) const {
    const double y0 = d.x() / l00_;
    const double y1 = (d.y() - l10_ * y0) / l11_;
    const double y2 = (d.z() - l20_ * y0 - l21_ * y1) / l22_;
    return y0 * y0 + y1 * y1 + y2 * y2;
  }

 private:
  double l00_ = 1.0, l10_ = 0.0, l11_ = 1.0, l20_ = 0.0, l21_ = 0.0, l22_ = 1.0;
  bool valid_ = false;
};

// Whether the closed-form inverse `inverse` of the positive definite M is accurate enough for
// the row spans and end tangents below: an upper bound of the condition number,
// lambda_max_upper_bound(M) * tr(M^-1) (tr(M^-1) >= 1 / lambda_min), under 1e6, so that the
// inverse's rounding (~1e2 cond eps relative) stays three orders of magnitude below their 1e-7
// slack. Near-singular shapes (a safety distance of 1e-6 m on one axis, a needle of E) fail it;
// found by tests/safety/near_singular_test.cc, where they made the row spans skip occupied nodes
// inside the ellipsoid.
constexpr double kMaxConditionForInverse = 1e6;
bool inverse_is_accurate(const Mat3& M, const Mat3& inverse) {
  const double bound = safety_internal::lambda_max_upper_bound(M) * inverse.trace();
  return bound > 0.0 && bound < kMaxConditionForInverse;
}

// Half-extents of the ellipsoid's axis-aligned bounding box: sqrt(M_ii) per axis.
Vec3 half_extent(const Mat3& M) { return M.diagonal().cwiseMax(0.0).cwiseSqrt(); }

// The span of each lattice row inside the ellipsoid {x : (x - c)^T M^-1 (x - c) <= 1}. Along the
// row (y, z), q(x) = m00 dx^2 + 2 beta dx + gamma (m = M^-1, beta = m01 dy + m02 dz,
// gamma = m11 dy^2 + 2 m12 dy dz + m22 dz^2) is lowest, gamma - beta^2 / m00, at
// dx = -beta / m00. The span is widened to q <= 1 + 1e-7, far above the rounding of m for any
// reasonably conditioned M, so that it never loses a node that the exact q puts inside. For an
// ill-conditioned M (inverse_is_accurate false) every span is the whole row: the box's nodes are
// all handed to the exact q.
class EllipsoidRows {
 public:
  // M positive definite. The closed-form (cofactor) inverse is cheap and, for the shapes of
  // this planner (condition numbers far below 1e6), well within the slack.
  EllipsoidRows(const Vec3& c, const Mat3& M) : c_(c), m_(M.inverse()) {
    inverse_m00_ = 1.0 / m_(0, 0);
    whole_rows_ = !inverse_is_accurate(M, m_);
  }
  safety_internal::RowSpan operator()(double y, double z) const {
    if (whole_rows_) {
      return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    }
    const double dy = y - c_.y();
    const double dz = z - c_.z();
    const double beta = m_(0, 1) * dy + m_(0, 2) * dz;
    const double gamma = m_(1, 1) * dy * dy + 2.0 * m_(1, 2) * dy * dz + m_(2, 2) * dz * dz;
    const double room = 1.0 + 1e-7 - (gamma - beta * beta * inverse_m00_);
    if (!(room >= 0.0)) return {};
    const double centre = c_.x() - beta * inverse_m00_;
    const double half = std::sqrt(room * inverse_m00_);
    return {centre - half, centre + half};
  }

 private:
  Vec3 c_;
  Mat3 m_;
  double inverse_m00_ = 1.0;
  bool whole_rows_ = false;
};

// The swept function f(t) of a node, its value and slope at both ends of the edge, from the
// endpoint shapes alone (f' = -2 d^T y - y^T (M_b - M_a) y with y = M^-1 (x - c), d = b - a).
// By convexity that classifies most nodes -- a value <= 1 is swept; a minimum at an end, or a
// tangent lower bound above 1, is clear -- before the per-edge diagonalization of EdgeSweep is
// worth building. The logic is EdgeSweep's own first step, so the answers agree up to rounding.
class EndTangents {
 public:
  enum class Verdict { kSwept, kClear, kUnknown };

  EndTangents(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b)
      : a_(a),
        b_(b),
        d_(b - a),
        delta_(M_b - M_a),
        inverse_a_(M_a.inverse()),
        inverse_b_(M_b.inverse()),
        accurate_(inverse_is_accurate(M_a, inverse_a_) && inverse_is_accurate(M_b, inverse_b_)) {}

  // kUnknown for every node when an end's inverse is not accurate: EdgeSweep decides.
  Verdict classify(const Vec3& x) const {
    if (!accurate_) return Verdict::kUnknown;
    const Vec3 r0 = x - a_;
    const Vec3 y0 = inverse_a_ * r0;
    const double f0 = r0.dot(y0);
    if (f0 <= 1.0) return Verdict::kSwept;
    const double df0 = -2.0 * d_.dot(y0) - y0.dot(delta_ * y0);
    if (df0 >= 0.0) return Verdict::kClear;
    const Vec3 r1 = x - b_;
    const Vec3 y1 = inverse_b_ * r1;
    const double f1 = r1.dot(y1);
    if (f1 <= 1.0) return Verdict::kSwept;
    const double df1 = -2.0 * d_.dot(y1) - y1.dot(delta_ * y1);
    if (df1 <= 0.0) return Verdict::kClear;
    const double t = std::clamp((f1 - f0 - df1) / (df0 - df1), 0.0, 1.0);
    return f0 + df0 * t > 1.0 + 1e-12 ? Verdict::kClear : Verdict::kUnknown;
  }

 private:
  Vec3 a_, b_, d_;
  Mat3 delta_, inverse_a_, inverse_b_;
  bool accurate_ = true;
};

}  // namespace

ExactSafetyTest::ExactSafetyTest(const OccupancyMap& map, bool widen_for_cells)
    : map_(map),
      cell_half_extent_(widen_for_cells ? map.occupied_cell_half_extent() : Vec3::Zero()),
      occupied_rows_(std::make_unique<safety_internal::OccupiedRows>(map)) {}

ExactSafetyTest::~ExactSafetyTest() = default;

bool ExactSafetyTest::posable(const Vec3& c, const Mat3& M) const {
  return raw_posable(c, cell_widened_pose(M, cell_half_extent_));
}

bool ExactSafetyTest::sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                  const Mat3& M_b) const {
  if (!(cell_half_extent_.maxCoeff() > 0.0)) return raw_sweep_clear(a, M_a, b, M_b);
  // One p for both ends, so that the widening commutes with the interpolation (safety.h).
  const double p = cell_trace_optimal_p(0.5 * (M_a + M_b), cell_half_extent_);
  return raw_sweep_clear(a, cell_widened_shape(M_a, cell_half_extent_, p), b,
                         cell_widened_shape(M_b, cell_half_extent_, p));
}

bool ExactSafetyTest::raw_posable(const Vec3& c, const Mat3& M) const {
  const QuadraticForm q(M);
  if (!q.valid() || !c.allFinite()) return false;
  const Vec3 r = half_extent(M);
  const IndexBox box = index_box(map_.geometry(), c - r, c + r);
  return !find_occupied(map_.geometry(), *occupied_rows_, box, EllipsoidRows(c, M),
                        [&](NodeId, const Vec3& x) { return q(x - c) <= 1.0; });
}

bool ExactSafetyTest::raw_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                      const Mat3& M_b) const {
  if (!a.allFinite() || !b.allFinite() || !safety_internal::positive_definite(M_a) ||
      !safety_internal::positive_definite(M_b)) {
    return false;
  }
  // M(t)_ii is linear in t, so max(M_a,ii, M_b,ii) bounds the box of every ellipsoid of the edge.
  const Vec3 r = half_extent(M_a).cwiseMax(half_extent(M_b));
  const IndexBox box = index_box(map_.geometry(), a.cwiseMin(b) - r, a.cwiseMax(b) + r);
  // lambda_max is convex in M, so no ellipsoid of the edge reaches farther from the segment
  // than the larger endpoint bound: the swept set lies in that capsule, and the capsule in the
  // ball about the midpoint of radius reach + |b - a| / 2, which gives the rows' spans. The
  // slack keeps rounding from skipping a swept node.
  const double reach_squared = std::max(safety_internal::lambda_max_upper_bound(M_a),
                                        safety_internal::lambda_max_upper_bound(M_b)) *
                               (1.0 + 1e-9);
  const Vec3 midpoint = 0.5 * (a + b);
  const double ball_radius = std::sqrt(reach_squared) * (1.0 + 1e-9) + 0.5 * (b - a).norm();
  const auto rows = [&](double y, double z) {
    return safety_internal::ball_row_span(midpoint, ball_radius, y, z);
  };
  // Each built on the first node that needs it: most boxes have none.
  std::optional<EndTangents> tangents;
  std::optional<EdgeSweep> sweep;
  const bool swept_obstacle =
      find_occupied(map_.geometry(), *occupied_rows_, box, rows, [&](NodeId, const Vec3& x) {
        if (safety_internal::squared_distance_to_segment(x, a, b) > reach_squared) return false;
        if (!tangents) tangents.emplace(a, M_a, b, M_b);
        const EndTangents::Verdict verdict = tangents->classify(x);
        if (verdict != EndTangents::Verdict::kUnknown) {
          return verdict == EndTangents::Verdict::kSwept;
        }
        if (!sweep) sweep.emplace(a, M_a, b, M_b);
        return sweep->contains(x);
      });
  return !swept_obstacle;
}

bool ExactSafetyTest::traversable(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                  const Mat3& M_b) const {
  return posable(a, M_a) && posable(b, M_b) && sweep_clear(a, M_a, b, M_b);
}

std::optional<PosabilityViolation> ExactSafetyTest::posability_violation(const Vec3& c,
                                                                         const Mat3& shape) const {
  const LatticeGeometry& g = map_.geometry();
  const Mat3 M = cell_half_extent_.maxCoeff() > 0.0
                     ? cell_widened_shape(shape, cell_half_extent_,
                                          cell_trace_optimal_p(shape, cell_half_extent_))
                     : shape;
  const QuadraticForm q(M);
  if (!q.valid() || !c.allFinite()) {
    const NodeIndex nearest =
        c.allFinite() ? safety_internal::clamped_nearest(g, c) : NodeIndex{0, 0, 0};
    return PosabilityViolation{nearest, std::numeric_limits<double>::infinity()};
  }
  const Vec3 r = half_extent(M);
  const IndexBox box = index_box(g, c - r, c + r);
  double deepest_q = std::numeric_limits<double>::infinity();
  NodeId deepest = 0;
  Vec3 offset = Vec3::Zero();
  find_occupied(map_.geometry(), *occupied_rows_, box, EllipsoidRows(c, M),
                [&](NodeId id, const Vec3& x) {
                  const double value = q(x - c);
                  // Strict: ties keep the first node in storage order, so the answer is
                  // deterministic.
                  if (value <= 1.0 && value < deepest_q) {
                    deepest_q = value;
                    deepest = id;
                    offset = x - c;
                  }
                  return false;
                });
  if (!(deepest_q <= 1.0)) return std::nullopt;
  // Along its ray from c the node leaves the ellipsoid at distance |x - c| / sqrt(q). At the
  // centre the ray is undefined; the shortest way out is the smallest semi-axis.
  const double missing = deepest_q > 0.0 ? offset.norm() * (1.0 / std::sqrt(deepest_q) - 1.0)
                                         : std::sqrt(std::max(0.0, safety_internal::lambda_min(M)));
  return PosabilityViolation{g.index(deepest), missing};
}

}  // namespace corridor
