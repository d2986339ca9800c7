#include "corridor/safety/safety.h"

// augmented_shape, swept_quadratic_min and EdgeSweep of safety.h.
#include <algorithm>
#include <cmath>
#include <optional>

namespace corridor {

Mat3 augmented_shape(const Mat3& E_X, const Mat3& S) {
  Mat3 two_sigma = 4.0 * E_X;  // not const: it may be returned
  const double trace_sigma = two_sigma.trace();
  const double trace_safety = S.trace();
  if (!(trace_sigma > 0.0)) return S;
  // The Minkowski sum with a point (no safety distance) is the 2-sigma ellipsoid itself, the
  // p -> infinity limit; forming (1 + p) S would give infinity times zero.
  if (!(trace_safety > 0.0)) return two_sigma;
  const double root_sigma = std::sqrt(trace_sigma);
  const double root_safety = std::sqrt(trace_safety);
  const double p = root_sigma / root_safety;
  return two_sigma + two_sigma * (root_safety / root_sigma) + (1.0 + p) * S;
}

Mat3 safety_shape(const Vec3& safety_distance) { return safety_distance.cwiseAbs2().asDiagonal(); }

Mat3 cell_widened_shape(const Mat3& M, const Vec3& cell_half_extent, double p) {
  if (!(cell_half_extent.maxCoeff() > 0.0)) return M;
  const Mat3 B = (3.0 * cell_half_extent.cwiseAbs2()).asDiagonal();
  return (1.0 + 1.0 / p) * M + (1.0 + p) * B;
}

Mat3 cell_widened_pose(const Mat3& M, const Vec3& cell_half_extent) {
  if (!(cell_half_extent.maxCoeff() > 0.0)) return M;
  return cell_widened_shape(M, cell_half_extent, cell_trace_optimal_p(M, cell_half_extent));
}

double cell_trace_optimal_p(const Mat3& M, const Vec3& cell_half_extent) {
  const double trace_cell = 3.0 * cell_half_extent.squaredNorm();
  const double trace_shape = M.trace();
  // A degenerate shape (caught by the tests' own checks) still gets a finite, positive p.
  if (!(trace_cell > 0.0) || !(trace_shape > 0.0) || !std::isfinite(trace_shape)) return 1.0;
  return std::sqrt(trace_shape / trace_cell);
}

namespace {

// Inverse of the Cholesky factor of a symmetric positive definite M (lower triangle read), or
// nullopt when a pivot is not positive. Written out: Eigen's generic triangular solve costs more
// than the whole factorization at this size.
std::optional<Mat3> inverse_cholesky_factor(const Mat3& M) {
  if (!(M(0, 0) > 0.0)) return std::nullopt;
  const double l00 = std::sqrt(M(0, 0));
  const double l10 = M(1, 0) / l00;
  const double l20 = M(2, 0) / l00;
  const double p1 = M(1, 1) - l10 * l10;
  if (!(p1 > 0.0)) return std::nullopt;
  const double l11 = std::sqrt(p1);
  const double l21 = (M(2, 1) - l20 * l10) / l11;
  const double p2 = M(2, 2) - l20 * l20 - l21 * l21;
  if (!(p2 > 0.0)) return std::nullopt;
  const double l22 = std::sqrt(p2);
  Mat3 inverse = Mat3::Zero();
  inverse(0, 0) = 1.0 / l00;
  inverse(1, 1) = 1.0 / l11;
  inverse(2, 2) = 1.0 / l22;
  inverse(1, 0) = -l10 * inverse(0, 0) / l11;
  inverse(2, 1) = -l21 * inverse(1, 1) / l22;
  inverse(2, 0) = -(l20 * inverse(0, 0) + l21 * inverse(1, 0)) / l22;
  return inverse;
}

// Eigen-decomposition C = V diag(lambda) V^T of a symmetric 3 x 3 matrix by cyclic Jacobi
// rotations. Jacobi is accurate to a few ulps in eigenvalues and in the reconstruction even for
// clustered eigenvalues -- the usual case here, since M_b is close to M_a and C close to the
// identity -- and converges quadratically: two or three sweeps.
struct SymmetricEigen {
  Vec3 values;
  Mat3 vectors;  // columns
};

SymmetricEigen jacobi_eigen(Mat3 C) {
  Mat3 V = Mat3::Identity();
  for (int sweep = 0; sweep < 16; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const double off = C(p, q);
        // Negligible against the diagonal: relative accuracy is already at rounding level.
        if (std::abs(off) <= 1e-15 * std::sqrt(std::abs(C(p, p) * C(q, q))) || off == 0.0) {
          continue;
        }
        rotated = true;
        // Golub and Van Loan's symmetric Schur rotation zeroing C(p, q).
        const double theta = (C(q, q) - C(p, p)) / (2.0 * off);
        const double t =
            (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(1.0 + theta * theta));
        const double c = 1.0 / std::sqrt(1.0 + t * t);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {  // C <- C J
          const double ckp = C(k, p), ckq = C(k, q);
          C(k, p) = c * ckp - s * ckq;
          C(k, q) = s * ckp + c * ckq;
        }
        for (int k = 0; k < 3; ++k) {  // C <- J^T C
          const double cpk = C(p, k), cqk = C(q, k);
          C(p, k) = c * cpk - s * cqk;
          C(q, k) = s * cpk + c * cqk;
        }
        C(p, q) = C(q, p) = 0.0;
        for (int k = 0; k < 3; ++k) {  // V <- V J
          const double vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
    }
    if (!rotated) break;
  }
  return {C.diagonal(), V};
}

}  // namespace

EdgeSweep::EdgeSweep(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) : a_(a) {
  if (!a.allFinite() || !b.allFinite() || !M_a.allFinite() || !M_b.allFinite()) return;
  const std::optional<Mat3> L_inv = inverse_cholesky_factor(M_a);
  if (!L_inv) return;
  // M_b read as symmetric from its lower triangle, like M_a.
  const Mat3 M_b_symmetric = M_b.selfadjointView<Eigen::Lower>();
  const Mat3 C = *L_inv * M_b_symmetric * L_inv->transpose();
  const SymmetricEigen eigen = jacobi_eigen(0.5 * (C + C.transpose()));
  lambda_ = eigen.values;
  if (!lambda_.allFinite() || !(lambda_.minCoeff() > 0.0)) return;
  mu_ = lambda_.array() - 1.0;
  to_diagonal_ = eigen.vectors.transpose() * *L_inv;
  g_ = to_diagonal_ * (b - a);
  valid_ = to_diagonal_.allFinite() && g_.allFinite();
}

namespace {

// f, f' and f'' of one edge's f(t) at a point t.
struct Jet {
  double t = 0.0;
  double f = 0.0;
  double df = 0.0;
  double d2f = 0.0;
};

// Where the tangents at lo (slope < 0) and hi (slope > 0) meet, and the value there: by
// convexity, a lower bound of f on [lo, hi].
struct TangentBound {
  double t = 0.0;
  double value = 0.0;
};

TangentBound tangent_bound(const Jet& lo, const Jet& hi) {
  const double t = (hi.f - lo.f + lo.df * lo.t - hi.df * hi.t) / (lo.df - hi.df);
  const double clamped = std::clamp(t, lo.t, hi.t);
  return {clamped, lo.f + lo.df * (clamped - lo.t)};
}

}  // namespace

double EdgeSweep::minimize(const Vec3& x, bool classify_only) const {
  if (!valid_) return 0.0;
  const Vec3 y0 = to_diagonal_ * (x - a_);
  // With D_i = (1 - t) + t lambda_i and r_i = y0_i - t g_i: f = sum r^2 / D,
  // f' = -sum r (2 g D + mu r) / D^2, f'' = 2 sum (g + mu y0)^2 / D^3.
  const auto evaluate = [&](double t) {
    Jet jet;
    jet.t = t;
    for (int i = 0; i < 3; ++i) {
      const double D = (1.0 - t) + t * lambda_(i);
      const double inv = 1.0 / D;
      const double r = y0(i) - t * g_(i);
      const double k = g_(i) + mu_(i) * y0(i);
      jet.f += r * r * inv;
      jet.df -= r * (2.0 * g_(i) * D + mu_(i) * r) * inv * inv;
      jet.d2f += 2.0 * k * k * inv * inv * inv;
    }
    return jet;
  };

  Jet lo;
  lo.f = y0.squaredNorm();
  if (classify_only && lo.f <= 1.0) return lo.f;
  lo.df = -(y0.array() * (2.0 * g_.array() + mu_.array() * y0.array())).sum();
  if (lo.df >= 0.0) return lo.f;
  Jet hi = evaluate(1.0);
  if (classify_only && hi.f <= 1.0) return hi.f;
  if (hi.df <= 0.0) return hi.f;

  // The minimum is interior: safeguarded Newton on f' (increasing), keeping a bracket
  // [lo, hi] with f'(lo) < 0 < f'(hi) and bisecting whenever Newton would leave it.
  double best = std::min(lo.f, hi.f);
  double t = tangent_bound(lo, hi).t;
  for (int iteration = 0; iteration < 100; ++iteration) {
    if (classify_only) {
      // The margin keeps the early answer equal to the converged one except within rounding.
      const double lower = tangent_bound(lo, hi).value;
      if (lower > 1.0 + 1e-12) return lower;
    }
    if (!(t > lo.t && t < hi.t)) t = 0.5 * (lo.t + hi.t);
    const Jet jet = evaluate(t);
    best = std::min(best, jet.f);
    if (classify_only && jet.f <= 1.0) return jet.f;
    if (jet.df == 0.0) break;
    if (jet.df < 0.0) {
      lo = jet;
    } else {
      hi = jet;
    }
    double next = jet.d2f > 0.0 ? t - jet.df / jet.d2f : 0.5 * (lo.t + hi.t);
    if (!(next > lo.t && next < hi.t)) next = 0.5 * (lo.t + hi.t);
    if (std::abs(next - t) <= 1e-15 || hi.t - lo.t <= 1e-15) {
      best = std::min(best, evaluate(next).f);
      break;
    }
    t = next;
  }
  return best;
}

double EdgeSweep::min_quadratic(const Vec3& x) const { return minimize(x, false); }

bool EdgeSweep::contains(const Vec3& x) const { return minimize(x, true) <= 1.0; }

double swept_quadratic_min(const Vec3& x, const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b) {
  return EdgeSweep(a, M_a, b, M_b).min_quadratic(x);
}

}  // namespace corridor
