#include "safety_internal.h"

#include <Eigen/Eigenvalues>

namespace corridor::safety_internal {

namespace {

constexpr double kBallMargin = 1e-9;

double gershgorin_bound(const Mat3& M) {
  double bound = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < 3; ++r) {
    double radius = 0.0;
    for (int c = 0; c < 3; ++c) {
      if (c != r) radius += std::abs(M(r, c));
    }
    bound = std::max(bound, M(r, r) + radius);
  }
  return bound;
}

// Wolkowicz and Styan (1980): lambda_max <= m + s sqrt(n - 1) with m = tr / n and
// s^2 = |M|_F^2 / n - m^2 = |M - m I|_F^2 / n; for n = 3, m + sqrt(2/3) |M - m I|_F.
double wolkowicz_styan_bound(const Mat3& M) {
  const double mean = M.trace() / 3.0;
  const double deviation = (M - mean * Mat3::Identity()).squaredNorm();
  return mean + std::sqrt(2.0 / 3.0 * deviation);
}

}  // namespace

bool positive_definite(const Mat3& N) {
  // Any infinity or NaN makes the sum non-finite; a finite overflow only makes the answer "no".
  if (!std::isfinite(N(0, 0) + N(1, 1) + N(2, 2) + N(1, 0) + N(2, 0) + N(2, 1))) return false;
  // L D L^T without square roots: the pivots of a Cholesky factorization, squared. Backward
  // stable like Cholesky, so positive pivots prove definiteness up to ~1e-15 of the norm.
  const double d0 = N(0, 0);
  if (!(d0 > 0.0)) return false;
  const double inverse_d0 = 1.0 / d0;
  const double l10 = N(1, 0) * inverse_d0;
  const double l20 = N(2, 0) * inverse_d0;
  const double d1 = N(1, 1) - N(1, 0) * l10;
  if (!(d1 > 0.0)) return false;
  const double e = N(2, 1) - N(2, 0) * l10;
  const double d2 = N(2, 2) - N(2, 0) * l20 - e * e / d1;
  return d2 > 0.0;
}

bool shape_inside_ball(const Mat3& M, double radius) {
  if (!(radius > 0.0)) return false;
  if (std::isinf(radius)) return M.allFinite();
  const double r2 = radius * radius * (1.0 - kBallMargin);
  Mat3 N = -M;
  N.diagonal().array() += r2;
  return positive_definite(N);
}

bool ball_inside_shape(const Mat3& M, double radius) {
  if (!(radius >= 0.0) || std::isinf(radius)) return false;
  const double r2 = radius * radius * (1.0 + kBallMargin);
  Mat3 N = M;
  N.diagonal().array() -= r2;
  return positive_definite(N);
}

double lambda_max_upper_bound(const Mat3& M) {
  if (!M.allFinite()) return std::numeric_limits<double>::infinity();
  const double bound = std::min(gershgorin_bound(M), wolkowicz_styan_bound(M));
  // Both are exact functions of the entries; the padding covers their rounding.
  return bound + 1e-12 * M.cwiseAbs().maxCoeff();
}

double lambda_min(const Mat3& M) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(M, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(0);
}

NodeIndex clamped_nearest(const LatticeGeometry& g, const Vec3& p) {
  // floor(x + 0.5) inlines where round() is a library call; which of two equidistant nodes is
  // taken does not matter to the callers.
  const Vec3 f = ((p - g.origin).array() / g.resolution.array() + 0.5).floor();
  // Clamp in floating point before converting, so that far-away points cannot overflow int.
  return {int(std::clamp(f.x(), 0.0, double(g.size.i - 1))),
          int(std::clamp(f.y(), 0.0, double(g.size.j - 1))),
          int(std::clamp(f.z(), 0.0, double(g.size.k - 1)))};
}

OccupiedRows::OccupiedRows(const OccupancyMap& map) {
  const LatticeGeometry& g = map.geometry();
  words_per_row_ = (std::size_t(g.size.i) + 63) / 64;
  const std::size_t rows = std::size_t(g.size.j) * std::size_t(g.size.k);
  bits_.assign(rows * words_per_row_, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    const NodeId first = NodeId(row * std::size_t(g.size.i));
    std::uint64_t* words = bits_.data() + row * words_per_row_;
    for (int i = 0; i < g.size.i; ++i) {
      if (map.occupied(first + NodeId(i))) words[i >> 6] |= std::uint64_t(1) << (i & 63);
    }
  }
}

IndexBox index_box(const LatticeGeometry& g, const Vec3& box_min, const Vec3& box_max) {
  IndexBox box;
  const int size[3] = {g.size.i, g.size.j, g.size.k};
  for (int axis = 0; axis < 3; ++axis) {
    const double res = g.resolution(axis);
    const double pad = 1e-9 * res;
    const double lo = std::ceil((box_min(axis) - pad - g.origin(axis)) / res);
    const double hi = std::floor((box_max(axis) + pad - g.origin(axis)) / res);
    // Compare in floating point before converting, so that huge or NaN bounds cannot overflow.
    const double lo_clipped = std::max(lo, 0.0);
    const double hi_clipped = std::min(hi, double(size[axis] - 1));
    if (!(lo_clipped <= hi_clipped)) return box;
    box.lo[axis] = int(lo_clipped);
    box.hi[axis] = int(hi_clipped);
  }
  box.empty = false;
  return box;
}

}  // namespace corridor::safety_internal
