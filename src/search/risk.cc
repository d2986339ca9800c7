#include "corridor/search/risk.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "corridor/safety/safety.h"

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

double normal_tail(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

namespace {

double normal_density(double x) {
  return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
}

// P(z >= level) for z ~ N(0, var); a degenerate z is at 0.
double tail_at(double level, double var) {
  if (!(var > 0.0)) return level > 0.0 ? 0.0 : 1.0;
  return normal_tail(level / std::sqrt(var));
}

// P(level - delta <= z < level), delta >= 0, given tail = tail_at(level, var).
double band(double level, double tail, double delta, double var) {
  return std::max(0.0, tail_at(level - delta, var) - tail);
}

}  // namespace

double upcrossing_rate(double level, double level_rate, double var_z, double var_dz,
                       double cov_z_dz) {
  if (!(var_z > 0.0)) return 0.0;
  const double s_z = std::sqrt(var_z);
  const double density = normal_density(level / s_z) / s_z;
  if (density == 0.0) return 0.0;
  // z' - c' given z = c: Gaussian with this mean and variance.
  const double mean = cov_z_dz / var_z * level - level_rate;
  const double var = std::max(0.0, var_dz - cov_z_dz * cov_z_dz / var_z);
  double positive_part = std::max(mean, 0.0);
  if (var > 0.0) {
    const double s = std::sqrt(var);
    // E[(z' - c')^+] is never negative; the two terms nearly cancel far in the lower tail,
    // where rounding must not make the edge's bound (and so a label's risk) decrease.
    positive_part = std::max(0.0, mean * normal_tail(-mean / s) + s * normal_density(mean / s));
  }
  return density * positive_part;
}

CollisionRiskBound::CollisionRiskBound(const PlanningContext& context)
    : field_(dynamic_cast<const DistanceFieldSafetyTest*>(&context.safety)),
      geometry_(&context.geometry()),
      reach_shape_(cell_widened_pose(safety_shape(context.scenario.vehicle.safety_distance),
                                     context.map.occupied_cell_half_extent())),
      s_max_(std::sqrt(
          std::max(0.0, Eigen::SelfAdjointEigenSolver<Mat3>(reach_shape_, Eigen::EigenvaluesOnly)
                            .eigenvalues()
                            .maxCoeff()))),
      // A lattice move spans at most one step per axis; the margin keeps every move one piece.
      max_piece_m_(context.geometry().resolution.norm() * (1.0 + 1e-9)) {
  if (field_ == nullptr) {
    own_ = std::make_unique<DistanceFieldSafetyTest>(context.map);
    field_ = own_.get();
  }
}

CollisionRiskBound::~CollisionRiskBound() = default;

double CollisionRiskBound::support(const Vec3& n) const {
  return std::sqrt(std::max(0.0, n.dot(reach_shape_ * n)));
}

// Finite differences of the field at the node nearest p, one lattice step per axis: side 0
// central, +1 forward, -1 backward.
Vec3 CollisionRiskBound::gradient(const Vec3& p, int side) const {
  const LatticeGeometry& g = *geometry_;
  const Vec3 q = g.position(g.nearest_unclamped(p));
  Vec3 grad = Vec3::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 step = Vec3::Zero();
    step[axis] = g.resolution[axis];
    const double forward = side >= 0 ? field_->clearance_at(q + step) : field_->clearance_at(q);
    const double backward = side <= 0 ? field_->clearance_at(q - step) : field_->clearance_at(q);
    const double span = (side == 0 ? 2.0 : 1.0) * g.resolution[axis];
    grad[axis] =
        std::isfinite(forward) && std::isfinite(backward) ? (forward - backward) / span : 0.0;
  }
  return grad;
}

EdgePlanes CollisionRiskBound::planes(const Vec3& a, const Vec3& b) const {
  EdgePlanes out;
  out.clearance_m = field_->segment_clearance(a, b);
  if (!std::isfinite(out.clearance_m)) return out;  // nothing occupied: no face
  // The point of the edge nearest an obstacle (samples half a resolution apart), where the face
  // is read off the field.
  const double spacing = 0.5 * geometry_->resolution.minCoeff();
  const int samples = std::max(1, int(std::ceil((b - a).norm() / spacing)));
  Vec3 nearest = a;
  double nearest_clearance = field_->clearance_at(a);
  for (int s = 1; s <= samples; ++s) {
    const Vec3 p = a + (double(s) / samples) * (b - a);
    const double c = field_->clearance_at(p);
    if (c < nearest_clearance) {
      nearest_clearance = c;
      nearest = p;
    }
  }
  constexpr double kDegenerate = 0.25;  // |grad d| is 1 away from ridges of the field
  const auto face = [&](const Vec3& grad) {
    const Vec3 n = -grad.normalized();
    return RiskPlane{n, n.dot(nearest) + out.clearance_m};
  };
  const Vec3 central = gradient(nearest, 0);
  const Vec3 forward = gradient(nearest, 1), backward = gradient(nearest, -1);
  const bool one_sided_ok = forward.norm() > kDegenerate && backward.norm() > kDegenerate;
  if (one_sided_ok && forward.normalized().dot(backward.normalized()) < 0.5) {
    // A ridge: obstacles on two sides, one face each.
    out.planes[0] = face(forward);
    out.planes[1] = face(backward);
    out.count = 2;
  } else if (central.norm() > kDegenerate) {
    out.planes[0] = face(central);
    out.count = 1;
  } else {
    out.ridge_fallback = true;
  }
  return out;
}

double CollisionRiskBound::edge(const Vec3& a, const Vec3& b, double duration_s,
                                std::span<const Mat6> E, const EdgePlanes* previous,
                                EdgePlanes* out, const EdgePlanes* faces,
                                const EdgeEntryTerms* entries) const {
  // A lattice move is one track. A longer edge (a smoothed shortcut) is charged as consecutive
  // pieces no longer than a move, each with the faces near it: one plane read off the edge's
  // closest point would stand for every obstacle along a long edge (a wall's plane carried back
  // to the start, where E is widest; a second building not covered at all).
  const std::size_t n = E.size() >= 2 ? E.size() - 1 : 0;
  const auto pieces = std::size_t(std::ceil((b - a).norm() / max_piece_m_));
  if (pieces <= 1 || n < 2) return track(a, b, duration_s, E, previous, out, faces, entries);
  const std::size_t count = std::min(pieces, n);
  std::array<EdgePlanes, 2> piece_faces{};
  const EdgePlanes* before = previous;
  double total = 0.0;
  std::size_t j0 = 0;
  for (std::size_t piece = 1; piece <= count; ++piece) {
    const std::size_t j1 = piece * n / count;  // pieces end on samples
    const Vec3 pa = a + (double(j0) / double(n)) * (b - a);
    const Vec3 pb = a + (double(j1) / double(n)) * (b - a);
    EdgePlanes& here = piece_faces[piece % 2];
    total += track(pa, pb, duration_s * double(j1 - j0) / double(n), E.subspan(j0, j1 - j0 + 1),
                   before, &here, nullptr, nullptr);
    before = &here;
    j0 = j1;
  }
  if (out != nullptr) *out = *before;
  return total;
}

// Entry into a plane's track at a: beyond it in full, or crossed from a previous plane (z' >= c'
// and z < c needs z in [c - delta, c) or w = z' - z > c' - c + delta). E0: the flown error's
// covariance at a.
double CollisionRiskBound::entry_term(const RiskPlane& plane, double reach, const Vec3& a,
                                      const Vec3& b, const Mat6& E_at_a,
                                      const EdgePlanes* previous) const {
  const Vec3& nrm = plane.normal;
  const Mat3 E0 = E_at_a.topLeftCorner<3, 3>();
  // The level at the track's first sample, as track() writes it for sample 0.
  const double c1 = plane.offset - nrm.dot(a + 0.0 * (b - a)) - reach;
  double entry = tail_at(c1, nrm.dot(E0 * nrm));
  if (previous == nullptr) return entry;
  // Every term of the minimum is >= 0, so once it is 0 (the same face goes on) it stays 0.
  for (int q = 0; q < previous->count && entry != 0.0; ++q) {
    const RiskPlane& from = previous->planes[std::size_t(q)];
    const double c0 = from.offset - from.normal.dot(a) - support(from.normal);
    const double var0 = from.normal.dot(E0 * from.normal);
    const double tail0 = tail_at(c0, var0);
    const Vec3 w = nrm - from.normal;
    const double var_w = w.dot(E0 * w);
    const double s_w = std::sqrt(std::max(0.0, var_w));
    const auto jump = [&](double delta) {
      const double x = c1 - c0 + delta;  // P(w > x)
      const double crossed = s_w > 0.0 ? normal_tail(x / s_w) : (x < 0.0 ? 1.0 : 0.0);
      return band(c0, tail0, delta, var0) + crossed;
    };
    entry = std::min(entry, jump(0.0));
    for (int step = 0; step <= 20 && entry != 0.0; ++step) {
      const double delta = c0 - c1 + 0.5 * double(step) * s_w;
      if (delta >= 0.0) entry = std::min(entry, jump(delta));
    }
  }
  return entry;
}

double CollisionRiskBound::entry_bound(const Vec3& a, const Vec3& b, const Mat6& E_at_a,
                                       const EdgePlanes* previous, const EdgePlanes& faces,
                                       EdgeEntryTerms* terms) const {
  // edge() sums, per face, its entry term and then non-negative up-crossing terms; adding
  // non-negative numbers never lowers a floating-point sum, so the entry terms summed in the same
  // order are no larger than the edge's bound.
  if (terms != nullptr) terms->known = false;
  if (std::ceil((b - a).norm() / max_piece_m_) > 1.0 || faces.ridge_fallback) return 0.0;
  double total = 0.0;
  for (int k = 0; k < faces.count; ++k) {
    const RiskPlane& plane = faces.planes[std::size_t(k)];
    const double entry = entry_term(plane, support(plane.normal), a, b, E_at_a, previous);
    if (terms != nullptr) terms->term[std::size_t(k)] = entry;
    total += entry;
  }
  if (terms != nullptr) terms->known = true;
  return total;
}

double CollisionRiskBound::track(const Vec3& a, const Vec3& b, double duration_s,
                                 std::span<const Mat6> E, const EdgePlanes* previous,
                                 EdgePlanes* out, const EdgePlanes* faces,
                                 const EdgeEntryTerms* entries) const {
  const EdgePlanes here = faces != nullptr ? *faces : planes(a, b);
  const bool entries_known = faces != nullptr && entries != nullptr && entries->known;
  if (out != nullptr) *out = here;
  if (E.size() < 2) return 1.0;
  const std::size_t n = E.size() - 1;
  if (here.ridge_fallback) {
    // Boole over the samples with the ball of S's largest semi-axis (rigorous, loose; rare).
    double total = 0.0;
    for (const Mat6& e : E) {
      total += deviation_probability_bound(e.topLeftCorner<3, 3>(), here.clearance_m - s_max_);
    }
    return total;
  }
  const double dt = duration_s / double(n);
  const Vec3 velocity = duration_s > 0.0 ? Vec3((b - a) / duration_s) : Vec3::Zero();
  double total = 0.0;
  for (int k = 0; k < here.count; ++k) {
    const RiskPlane& plane = here.planes[std::size_t(k)];
    const Vec3& nrm = plane.normal;
    const double reach = support(nrm);
    const double level_rate = -nrm.dot(velocity);
    const auto level = [&](std::size_t j) {
      return plane.offset - nrm.dot(a + (double(j) / double(n)) * (b - a)) - reach;
    };
    const auto rate = [&](std::size_t j) {
      const Mat6& e = E[j];
      return upcrossing_rate(level(j), level_rate, nrm.dot(e.topLeftCorner<3, 3>() * nrm),
                             nrm.dot(e.bottomRightCorner<3, 3>() * nrm),
                             nrm.dot(e.topRightCorner<3, 3>() * nrm));
    };
    const double entry = entries_known ? entries->term[std::size_t(k)]
                                       : entry_term(plane, reach, a, b, E[0], previous);
    total += entry;
    // Up-crossings within the edge: the rate's larger end value over each sub-step.
    double previous_rate = rate(0);
    for (std::size_t j = 1; j <= n; ++j) {
      const double r = rate(j);
      total += dt * std::max(previous_rate, r);
      previous_rate = r;
    }
  }
  return total;
}

PathRisk path_risk_bound(const PlanningContext& context, std::span<const PathStep> steps,
                         ExecutionModelKind execution_model) {
  PathEvaluationOptions options;
  options.collision_risk = true;
  PathEvaluation flown = evaluate_path(context, steps, execution_model, options);
  PathRisk result;
  if (!flown.valid) {
    result.problem = std::move(flown.problem);
    return result;
  }
  result.bound = flown.risk_bound;
  result.per_edge = std::move(flown.risk_per_edge);
  return result;
}

}  // namespace corridor
