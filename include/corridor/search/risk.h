// Chance constraint: a bound on the probability that a flight of a path touches an obstacle
// (issue 17; the derivation is docs/model.md section 8b, its Monte Carlo check docs/risk.md).
//
// A flight collides when the safety ellipsoid S around the true position X = X* + e contains an
// occupied node (the simulator's test). Near each edge the obstacle is modelled by the half-space
// beyond the nearest obstacle's face: the plane normal to the distance field's gradient (toward
// the obstacle), at the edge's clearance. The displaced S reaches into that half-space only when
// z = n^T e reaches c(t) = offset - n^T X*(t) - sqrt(n^T S n) (S's real extent along n), so for
// e ~ N(0, E) the probability at one instant is Phi(-c / sqrt(n^T E_X n)), exactly the
// probability of the half-space event (conservative when the obstacle region is convex and lies
// beyond the plane; the approximation is listed in docs/model.md).
//
// Over time the events of consecutive instants are almost the same event; instead of summing
// them (Boole over sub-steps), a flight's contact with one plane is charged once at the start of
// the plane's track (the probability of being beyond it then, or of having crossed from the
// previous track's plane into it) plus the expected number of up-crossings of the moving level
// by the Gaussian process z(t) with derivative n^T (V - V*) (Rice's formula, from E's position
// and velocity blocks at each sample). Both are upper bounds of the first-entry probability, so
// the sum over tracks and edges bounds the probability of any contact under the half-space model.
//
// Thread safety: CollisionRiskBound is immutable after construction.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"

namespace corridor {

class DistanceFieldSafetyTest;

// P(chi^2_3 >= x) = erfc(sqrt(x / 2)) + sqrt(2 x / pi) exp(-x / 2); 1 for x <= 0.
double chi_square3_tail(double x);

// Upper bound of P(|e| >= radius_m) for e ~ N(0, E_X): Q_3(radius^2 / lambda_max(E_X)).
// 1 when radius_m <= 0; 0 when E_X = 0 and radius_m > 0.
double deviation_probability_bound(const Mat3& E_X, double radius_m);

// Phi(-x), the standard normal upper tail.
double normal_tail(double x);

// Expected up-crossings per second of a moving level c(t) by a zero-mean Gaussian process z(t)
// (Rice's formula): phi(c / s_z) / s_z * E[(z' - c')^+ | z = c], for Var z = var_z, Var z' =
// var_dz, Cov(z, z') = cov_z_dz and the level's rate level_rate.
double upcrossing_rate(double level, double level_rate, double var_z, double var_dz,
                       double cov_z_dz);

// One obstacle face near an edge: every obstacle point y of the modelled region satisfies
// normal^T y >= offset (normal a unit vector pointing to the obstacle).
struct RiskPlane {
  Vec3 normal = Vec3::Zero();
  double offset = 0.0;
};

// The (at most two: one per side of a ridge of the distance field) faces that bound an edge.
struct EdgePlanes {
  std::array<RiskPlane, 2> planes{};
  int count = 0;                // 0: no obstacle in the map (no risk)
  bool ridge_fallback = false;  // the field's gradient vanished: the edge uses the ball bound
  double clearance_m = 0.0;     // lower bound of the distance field along the edge
};

// The entry terms of an edge's faces (one per plane of its EdgePlanes), as entry_bound() found
// them before the edge was flown; edge() then uses them instead of computing them again.
struct EdgeEntryTerms {
  std::array<double, 2> term{};
  bool known = false;  // false for an edge of several pieces or on the ball bound
};

class CollisionRiskBound {
 public:
  // Uses the context's distance field when its safety test is the DistanceFieldSafetyTest (the
  // pipeline's), and builds one otherwise.
  explicit CollisionRiskBound(const PlanningContext& context);
  ~CollisionRiskBound();
  CollisionRiskBound(const CollisionRiskBound&) = delete;
  CollisionRiskBound& operator=(const CollisionRiskBound&) = delete;

  // The faces that bound the edge from a to b (a function of the geometry alone).
  EdgePlanes planes(const Vec3& a, const Vec3& b) const;

  // The bound for one edge from a to b flown in n = E.size() - 1 equal sub-steps of duration_s /
  // n, E[j] the flown-error covariance [X - X*; V - V*] at sample j (0: at a, n: at b).
  // `previous` are the planes of the edge into a (nullptr for the first edge of a flight: then
  // the start is charged in full); the edge's own planes are returned through `out` when given.
  // An edge longer than a lattice move (a smoothed shortcut) is charged as consecutive pieces of
  // at most a move's length, each a track with the faces near it; `out` is then the last
  // piece's. `faces`, when given, must be planes(a, b): the caller's copy (the faces of a lattice
  // move are the same for every pair of modes flown along it), used for an edge of one piece.
  // `entries`, when given, must be entry_bound()'s terms for the same a, b, E[0], previous and
  // faces: the same numbers, not computed twice.
  double edge(const Vec3& a, const Vec3& b, double duration_s, std::span<const Mat6> E,
              const EdgePlanes* previous, EdgePlanes* out = nullptr,
              const EdgePlanes* faces = nullptr, const EdgeEntryTerms* entries = nullptr) const;
  // A lower bound of edge(a, b, duration_s, E, previous, nullptr, &faces) for every flight whose
  // first sample is E[0] = E_at_a (and E.size() >= 2): the faces' entry terms, known before the
  // edge is flown (0 for an edge of several pieces or on the ball bound). faces: planes(a, b).
  // The terms themselves go to `terms` when given, for edge().
  double entry_bound(const Vec3& a, const Vec3& b, const Mat6& E_at_a, const EdgePlanes* previous,
                     const EdgePlanes& faces, EdgeEntryTerms* terms = nullptr) const;
  double safety_radius_m() const { return s_max_; }

 private:
  // One track: the edge's faces (planes(a, b)), charged at its entry and for up-crossings.
  double track(const Vec3& a, const Vec3& b, double duration_s, std::span<const Mat6> E,
               const EdgePlanes* previous, EdgePlanes* out, const EdgePlanes* faces,
               const EdgeEntryTerms* entries) const;
  // A face's entry term at a (the start of its track from a to b), E_at_a the covariance there.
  double entry_term(const RiskPlane& plane, double reach, const Vec3& a, const Vec3& b,
                    const Mat6& E_at_a, const EdgePlanes* previous) const;
  Vec3 gradient(const Vec3& p, int side) const;
  double support(const Vec3& n) const;  // the reach shape's extent along n

  std::unique_ptr<DistanceFieldSafetyTest> own_;
  const DistanceFieldSafetyTest* field_ = nullptr;
  const LatticeGeometry* geometry_ = nullptr;
  // S, or where occupied nodes stand for cells, S widened for them exactly as the safety test
  // widens a pose (cell_widened_shape with the trace-optimal p): the simulator's collision event
  // is that test failing at the true position, and the widened shape contains S + cell, so the
  // bound covers both that event and the true contact with a cell.
  Mat3 reach_shape_ = Mat3::Zero();
  double s_max_ = 0.0;        // the reach shape's largest semi-axis
  double max_piece_m_ = 0.0;  // the longest lattice move: longer edges are charged in pieces
};

struct PathRisk {
  double bound = 0.0;            // sum over the edges (may exceed 1: then no information)
  std::vector<double> per_edge;  // edge k leads into node k + 1
  std::string problem;           // why it could not be evaluated (empty when it could)
  bool ok() const { return problem.empty(); }
};

// The bound of a whole path: evaluate_path with PathEvaluationOptions::collision_risk (every
// sub-step traced). A path that fails a check of the evaluation has no bound: `problem` says
// which.
PathRisk path_risk_bound(const PlanningContext& context, std::span<const PathStep> steps,
                         ExecutionModelKind execution_model);

}  // namespace corridor
