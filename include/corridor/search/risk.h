// Chance constraint: a bound on the probability that a flight of a path touches an obstacle
// (issue 17; the derivation is docs/model.md section 8b, its Monte Carlo check docs/risk.md).
//
// A flight collides when the safety ellipsoid S around the true position X contains an occupied
// node (the simulator's test). Every point of S lies within s_max (its largest semi-axis) of X,
// and the distance field is 1-Lipschitz, so a sub-step of nominal segment [p_{i-1}, p_i] whose
// clearance is at least c_i can only collide when the flown error e = X - X* at one of its two
// ends is at least rho_i = c_i - s_max long (the true motion between them is the straight
// segment, and |(1 - t) e_{i-1} + t e_i| <= max(|e_{i-1}|, |e_i|)). For e ~ N(0, E_X),
// |e|^2 <= lambda_max(E_X) chi^2_3, so P(|e| >= rho) <= Q_3(rho^2 / lambda_max), the chi-square
// tail with three degrees of freedom. Boole's inequality sums those over every sub-step sample of
// the flight; the sum bounds the probability of any contact under the model's Gaussian.
//
// Thread safety: CollisionRiskBound is immutable after construction.
#pragma once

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

class CollisionRiskBound {
 public:
  // Uses the context's distance field when its safety test is the DistanceFieldSafetyTest (the
  // pipeline's), and builds one otherwise.
  explicit CollisionRiskBound(const PlanningContext& context);
  ~CollisionRiskBound();
  CollisionRiskBound(const CollisionRiskBound&) = delete;
  CollisionRiskBound& operator=(const CollisionRiskBound&) = delete;

  // The bound for one edge from a to b flown in n = E_X.size() - 1 equal sub-steps, E_X[j] the
  // flown-path position covariance at sample j (0: at a, n: at b). Both end samples are
  // charged, so consecutive edges count their shared node twice (conservative).
  double edge(const Vec3& a, const Vec3& b, std::span<const Mat3> E_X) const;
  double safety_radius_m() const { return s_max_; }

 private:
  std::unique_ptr<DistanceFieldSafetyTest> own_;
  const DistanceFieldSafetyTest* field_ = nullptr;
  double s_max_ = 0.0;
};

struct PathRisk {
  double bound = 0.0;            // sum over the edges (may exceed 1: then no information)
  std::vector<double> per_edge;  // edge k leads into node k + 1
  std::string problem;           // why it could not be evaluated (empty when it could)
  bool ok() const { return problem.empty(); }
};

// The bound of a whole path, propagated from the scenario's initial belief exactly as
// evaluate_path does, with every sub-step traced.
PathRisk path_risk_bound(const PlanningContext& context, std::span<const PathStep> steps,
                         ExecutionModelKind execution_model);

}  // namespace corridor
