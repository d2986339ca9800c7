// Safety: is the vehicle, with its flown-path uncertainty, clear of every obstacle at a node
// (posable) and along an edge (traversable)? Paper section V.C, MODEL.md section 6.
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

#include <memory>
#include <optional>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor {

// Shape of the augmented ellipsoid for position covariance E_X (3 x 3) and safety shape
// S = diag(s^2): M = (1 + 1/p) 4 E_X + (1 + p) S, p = sqrt(tr(4 E_X) / tr(S)); M = S at E_X = 0.
Mat3 augmented_shape(const Mat3& E_X, const Mat3& S);
Mat3 safety_shape(const Vec3& safety_distance);

// min over t in [0, 1] of (x - c(t))^T M(t)^-1 (x - c(t)), c and M interpolated linearly from
// (a, M_a) to (b, M_b). The function of t is convex (matrix-fractional), so the minimum is found
// to machine precision. A point is swept when this is <= 1.
double swept_quadratic_min(const Vec3& x, const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b);

// Why a node is not posable, for messages a person can act on.
struct PosabilityViolation {
  NodeIndex obstacle;         // the occupied node deepest inside the ellipsoid
  double clearance_missing;   // m: how far that node would have to move out along its direction
};

// The safety test: an extension point (exact, or faster with the same answers).
// Contract: `traversable` never accepts an edge the exact test of MODEL.md section 6 rejects;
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
class ExactSafetyTest final : public SafetyTest {
 public:
  explicit ExactSafetyTest(const OccupancyMap& map) : map_(map) {}
  bool posable(const Vec3& c, const Mat3& M) const override;
  bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  // The deepest violation at c, or nullopt when posable.
  std::optional<PosabilityViolation> posability_violation(const Vec3& c, const Mat3& M) const;

 private:
  const OccupancyMap& map_;
};

// First asks a Euclidean distance field of the occupied nodes whether the set is certainly clear
// (its largest semi-axis shorter than the clearance), and only otherwise runs the exact test.
class DistanceFieldSafetyTest final : public SafetyTest {
 public:
  explicit DistanceFieldSafetyTest(const OccupancyMap& map);
  bool posable(const Vec3& c, const Mat3& M) const override;
  bool traversable(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  bool sweep_clear(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  // Distance (m) from node position to the nearest occupied node; +infinity when none.
  double clearance(NodeId node) const { return clearance_[node]; }
  double clearance_at(const Vec3& p) const;  // lower bound of the clearance at any point p

 private:
  const OccupancyMap& map_;
  ExactSafetyTest exact_;
  std::vector<float> clearance_;
  double max_cell_half_diagonal_ = 0.0;
};

}  // namespace corridor
