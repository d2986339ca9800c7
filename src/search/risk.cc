#include "corridor/search/risk.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "corridor/safety/safety.h"
#include "corridor/search/edge_evaluator.h"
#include "format.h"

namespace corridor {

double chi_square3_tail(double x) {
  if (!(x > 0.0)) return 1.0;
  return std::erfc(std::sqrt(0.5 * x)) + std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x);
}

double deviation_probability_bound(const Mat3& E_X, double radius_m) {
  if (!(radius_m > 0.0)) return 1.0;
  Eigen::SelfAdjointEigenSolver<Mat3> eigen;
  eigen.computeDirect(0.5 * (E_X + E_X.transpose()), Eigen::EigenvaluesOnly);
  const double lambda_max = eigen.eigenvalues().maxCoeff();
  if (!std::isfinite(lambda_max)) return 1.0;
  if (!(lambda_max > 0.0)) return 0.0;
  return chi_square3_tail(radius_m * radius_m / lambda_max);
}

CollisionRiskBound::CollisionRiskBound(const PlanningContext& context)
    : field_(dynamic_cast<const DistanceFieldSafetyTest*>(&context.safety)),
      s_max_(context.scenario.vehicle.safety_distance.maxCoeff()) {
  if (field_ == nullptr) {
    own_ = std::make_unique<DistanceFieldSafetyTest>(context.map);
    field_ = own_.get();
  }
}

CollisionRiskBound::~CollisionRiskBound() = default;

double CollisionRiskBound::edge(const Vec3& a, const Vec3& b, std::span<const Mat3> E_X) const {
  if (E_X.size() < 2) return 1.0;
  const std::size_t n = E_X.size() - 1;
  // rho_i: how far the flown error must reach for sub-step i (from sample i - 1 to i) to touch.
  const auto sample = [&](std::size_t i) { return a + (double(i) / double(n)) * (b - a); };
  double total = 0.0;
  double previous_rho = 0.0;
  Vec3 previous_point = a;
  for (std::size_t i = 1; i <= n; ++i) {
    const Vec3 point = sample(i);
    const double rho = field_->segment_clearance(previous_point, point) - s_max_;
    // Sample i - 1 is charged with the smaller of its two sub-steps' radii (sample 0: only the
    // first).
    const double rho_before = i == 1 ? rho : std::min(rho, previous_rho);
    total += deviation_probability_bound(E_X[i - 1], rho_before);
    previous_rho = rho;
    previous_point = point;
  }
  total += deviation_probability_bound(E_X[n], previous_rho);
  return total;
}

namespace {

template <int N>
PathRisk path_risk(const PlanningContext& context, std::span<const PathStep> steps,
                   ExecutionModelKind kind) {
  PathRisk result;
  if (steps.empty()) {
    result.problem = "the path is empty";
    return result;
  }
  const LatticeGeometry& g = context.geometry();
  const CollisionRiskBound bound(context);
  internal::EdgeEvaluator<N> evaluator(context, kind);
  Belief<N> belief = evaluator.initial_belief();
  std::vector<Belief<N>> trace;
  std::vector<Mat3> samples;
  for (std::size_t e = 1; e < steps.size(); ++e) {
    const NodeId a = g.id(steps[e - 1].node), b = g.id(steps[e].node);
    samples.clear();
    samples.push_back(belief.E.template topLeftCorner<3, 3>());
    // The chain of beliefs is evaluate_path's (untraced, with its fast paths); the samples come
    // from a traced copy, equal to it up to rounding.
    Belief<N> traced = belief;
    trace.clear();
    if (!evaluator.propagate(a, b, steps[e].navigation, steps[e].guidance, traced, nullptr,
                             &trace) ||
        !evaluator.propagate(a, b, steps[e].navigation, steps[e].guidance, belief)) {
      result.problem = std::string(descriptor(steps[e].guidance).unavailable_text) +
                       " on the edge into node " + internal::format_index(steps[e].node);
      return result;
    }
    for (const Belief<N>& sub : trace) samples.push_back(sub.E.template topLeftCorner<3, 3>());
    if (trace.empty()) samples.push_back(samples.front());  // a zero-length edge
    const double risk = bound.edge(g.position(a), g.position(b), samples);
    result.per_edge.push_back(risk);
    result.bound += risk;
  }
  return result;
}

}  // namespace

PathRisk path_risk_bound(const PlanningContext& context, std::span<const PathStep> steps,
                         ExecutionModelKind execution_model) {
  return context.scenario.navigation.bias_state ? path_risk<9>(context, steps, execution_model)
                                                : path_risk<6>(context, steps, execution_model);
}

}  // namespace corridor
