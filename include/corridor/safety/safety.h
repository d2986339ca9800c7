// Safety: is the vehicle, with its flown-path uncertainty, clear of every obstacle at a node
// (posable) and along an edge (traversable)? Paper section V.C, docs/model.md section 6.
//
// The vehicle occupies the augmented ellipsoid: the outer ellipsoid of the Minkowski sum of the
// 2-sigma ellipsoid of E's position block and the safety ellipsoid S. Along an edge its centre
// and shape matrix are interpolated linearly; the swept set contains the paper's truncated
// elliptic cone, so the test is conservative.
//
// Shape matrices M describe the set {x : (x - c)^T M^-1 (x - c) <= 1}; metres squared.
//
// Thread safety: a SafetyTest is immutable after construction; queries may run concurrently.
#pragma once

#include <bit>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor {

namespace safety_internal {
class OccupiedRows;
}

// Shape of the augmented ellipsoid for position covariance E_X (3 x 3) and safety shape
// S = diag(s^2): M = (1 + 1/p) 4 E_X + (1 + p) S, p = sqrt(tr(4 E_X) / tr(S)); M = S at E_X = 0.
// Every p > 0 gives an ellipsoid containing the Minkowski sum (its support function
// sqrt(v^T M v) >= sqrt(v^T 4 E_X v) + sqrt(v^T S v)); this p is the trace-optimal one.
// p is formed as sqrt(tr 4E_X) / sqrt(tr S), so a tiny E_X can neither underflow p to 0 nor
// overflow 4 E_X / p (|4E_X / p| <= sqrt(tr 4E_X tr S)); M -> S continuously as E_X -> 0, and
// tr(4 E_X) <= 0 (E_X = 0) returns S exactly.
Mat3 augmented_shape(const Mat3& E_X, const Mat3& S);
Mat3 safety_shape(const Vec3& safety_distance);

// Occupied nodes that stand for cells (OccupancyMap::occupied_cell_half_extent() = h > 0): the
// cell [-h, h] lies in the ellipsoid B = diag(3 h^2) (its corners on B's surface), so an
// ellipsoid M misses every point of an occupied cell when the cell's node lies outside
//   M + B (p) = (1 + 1/p) M + (1 + p) B,   any p > 0,
// which contains the Minkowski sum of M and B (support functions, as for augmented_shape).
// For one fixed p the map M -> M + B (p) is affine, so an edge whose end shapes are widened with
// the same p sweeps, at every t, a superset of the widened M(t): the swept test stays sound.
// `cell_trace_optimal_p(M, h)` = sqrt(tr M / tr B) minimizes the widened trace. h = 0 returns M.
Mat3 cell_widened_shape(const Mat3& M, const Vec3& cell_half_extent, double p);
double cell_trace_optimal_p(const Mat3& M, const Vec3& cell_half_extent);
// A pose's shape as the safety tests check it: M widened with its trace-optimal p, or M itself
// when nodes are points (h = 0).
Mat3 cell_widened_pose(const Mat3& M, const Vec3& cell_half_extent);

// min over t in [0, 1] of (x - c(t))^T M(t)^-1 (x - c(t)), c and M interpolated linearly from
// (a, M_a) to (b, M_b). The function of t is convex (matrix-fractional), so the minimum is found
// to machine precision. A point is swept when this is <= 1. For many points of one edge use
// EdgeSweep, which does the per-edge work once.
double swept_quadratic_min(const Vec3& x, const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b);

// The swept set of one edge, prepared for many point queries.
//
// M_a and M_b are diagonalized simultaneously once (M_a = W W^T, M_b = W diag(lambda) W^T, from a
// Cholesky factor L of M_a and cyclic Jacobi on L^-1 M_b L^-T, accurate even when M_b ~ M_a
// makes the eigenvalues cluster), so that
// M(t) = W diag(1 - t + t lambda_i) W^T and, with y(t) = W^-1 (x - c(t)) linear in t,
//   f(t) = sum_i y_i(t)^2 / (1 - t + t lambda_i),
// whose second derivative 2 sum_i (g_i + (lambda_i - 1) y_i(0))^2 / (1 - t + t lambda_i)^3
// (g = W^-1 (b - a)) is >= 0. A query costs a 3 x 3 product and a few safeguarded Newton steps.
//
// Preconditions: finite inputs, M_a and M_b symmetric positive definite. When they are not,
// valid() is false and every point is reported swept (min_quadratic 0): conservative.
class EdgeSweep {
 public:
  EdgeSweep(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b);

  // min over t in [0, 1] of f(t), to machine precision (an upper bound of the true minimum
  // within a few ulps).
  double min_quadratic(const Vec3& x) const;
  // min_quadratic(x) <= 1, with early exits: a value <= 1 seen on the way proves it swept; a
  // convexity (tangent) lower bound above 1 proves it clear.
  bool contains(const Vec3& x) const;
  bool valid() const { return valid_; }

 private:
  double minimize(const Vec3& x, bool classify_only) const;

  Vec3 a_ = Vec3::Zero();
  Mat3 to_diagonal_ = Mat3::Identity();  // W^-1
  Vec3 g_ = Vec3::Zero();                // W^-1 (b - a)
  Vec3 lambda_ = Vec3::Ones();           // generalized eigenvalues of (M_b, M_a)
  Vec3 mu_ = Vec3::Zero();               // lambda - 1: d/dt of the diagonal of M(t)
  bool valid_ = false;
};

// Why a node is not posable, for messages a person can act on.
struct PosabilityViolation {
  NodeIndex obstacle;        // the occupied node deepest inside the ellipsoid
  double clearance_missing;  // m: how far that node would have to move out along its direction
};

// The safety test: an extension point (exact, or faster with the same answers).
// Contract: `traversable` never accepts an edge the exact test of docs/model.md section 6 rejects;
// both endpoints' posability is part of traversability.
class SafetyTest {
 public:
  virtual ~SafetyTest() = default;
  virtual bool posable(const Vec3& c, const Mat3& M) const = 0;
  virtual bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b) const = 0;
  // Only the swept part, for callers that already know both endpoints are posable.
  virtual bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b) const = 0;
};

// Visits every occupied node of the bounding box of the set: the reference implementation.
// When the map's occupied nodes stand for cells (occupied_cell_half_extent() > 0) every shape is
// first widened by the cell (cell_widened_shape: a pose with its trace-optimal p, an edge's two
// ends with one shared p), so "clear" means clear of every occupied cell; `widen_for_cells`
// false skips that (for a caller that has widened the shapes itself).
// Posable: the box has half-extent sqrt(M_ii) per axis. Swept: per axis
// [min(a, b) - r, max(a, b) + r], r_i = sqrt(max(M_a,ii, M_b,ii)) (M(t)_ii is linear in t);
// nodes farther from the segment than the largest semi-axis bound are skipped without changing
// the answer. Shapes that are not finite and positive definite are answered "not safe".
//
// Construction indexes the map once (O(nodes), a bit a node): the occupied nodes of every x row
// as 64-bit words, so that a scan costs a find-first-set per row of the box plus the work on the
// occupied nodes, not a byte test per node. The map must outlive the test and not change.
class ExactSafetyTest final : public SafetyTest {
 public:
  explicit ExactSafetyTest(const OccupancyMap& map, bool widen_for_cells = true);
  ~ExactSafetyTest() override;
  bool posable(const Vec3& c, const Mat3& M) const override;
  bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  // The deepest violation at c (the occupied node with the smallest quadratic form q <= 1), or
  // nullopt when posable. clearance_missing = |x - c| (1 / sqrt(q) - 1); for a node at the
  // centre (q = 0) it is the smallest semi-axis sqrt(lambda_min(M)), the shortest way out. For a
  // shape that is not finite and positive definite: the node nearest c (clamped into the
  // lattice) with clearance_missing = +infinity.
  std::optional<PosabilityViolation> posability_violation(const Vec3& c, const Mat3& M) const;

 private:
  bool raw_posable(const Vec3& c, const Mat3& M) const;
  bool raw_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const;

  const OccupancyMap& map_;
  Vec3 cell_half_extent_ = Vec3::Zero();  // zero: occupied nodes are points
  // The occupied nodes as bits per x row (safety_internal::OccupiedRows: 1/8 byte a node).
  std::unique_ptr<const safety_internal::OccupiedRows> occupied_rows_;
};

// First asks a Euclidean distance field of the occupied nodes whether the set is certainly clear
// (its largest semi-axis shorter than the clearance) or, for a pose, certainly hit (the nearest
// occupied node closer than its smallest semi-axis), and only otherwise runs the exact test, so
// its answers are the exact test's answers.
//
// The field is the exact Euclidean distance transform of the occupied node positions
// (Felzenszwalb-Huttenlocher, separable, anisotropic resolution; O(nodes)), stored as float
// rounded toward zero so that it never overstates a clearance. Cells (see ExactSafetyTest) are
// handled by widening every shape, once, at the public entry points.
class DistanceFieldSafetyTest final : public SafetyTest {
 public:
  // `stop` is polled per plane of lines of the transform; a stopped field keeps clearance 0 where
  // it was not finished (conservative: the fast paths then prove nothing safe), and the caller must
  // not plan with it (check stop->stopped()).
  explicit DistanceFieldSafetyTest(const OccupancyMap& map, const StopCondition* stop = nullptr);
  bool posable(const Vec3& c, const Mat3& M) const override;
  bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  // Distance (m) from node position to the nearest occupied node; +infinity when none.
  double clearance(NodeId node) const { return std::bit_cast<float>(clearance_bits_[node]); }
  // Lower bound of the clearance at any point p: the clearance of the nearest node (clamped into
  // the lattice) minus the distance from p to it (triangle inequality). -infinity for a
  // non-finite p.
  double clearance_at(const Vec3& p) const;
  // Upper bound of the clearance at p: that of the nearest node plus the distance to it.
  double clearance_upper_at(const Vec3& p) const;
  // Lower bound of the clearance of every point of the segment [a, b]: the segment is sampled
  // at spacing <= twice the largest resolution (a lattice edge: its two ends), and between two
  // samples with bounds c0, c1 at distance h no point has less than
  // min over s of max(c0 - s, c1 - (h - s)).
  double segment_clearance(const Vec3& a, const Vec3& b) const;

  // The fast paths alone: true only when the field proves the answer; false means "ask the
  // exact test". Exposed so that tests can check they never contradict it.
  // Safe: lambda_max(M) < clearance^2 (and along an edge lambda_max(M(t)) <= the endpoints').
  bool certainly_posable(const Vec3& c, const Mat3& M) const;
  bool certainly_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const;
  // Unsafe: the nearest occupied node is closer than sqrt(lambda_min(M)), so it is inside.
  // (The sweep has no such test: its callers have checked both ends, and an interior hit the
  // field could prove is too rare to pay for the look-ups.)
  bool certainly_not_posable(const Vec3& c, const Mat3& M) const;

 private:
  bool raw_posable(const Vec3& c, const Mat3& M) const;
  bool raw_certainly_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                 const Mat3& M_b) const;
  bool raw_sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const;

  const OccupancyMap& map_;
  Vec3 cell_half_extent_ = Vec3::Zero();
  ExactSafetyTest exact_;
  // The clearance of every node, float bits (the transform is built in place in this table).
  std::vector<std::uint32_t> clearance_bits_;
};

}  // namespace corridor
