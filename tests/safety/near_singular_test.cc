// Issue 7, item 5: near-singular shapes never make a safety test accept a collision.
//
// Shapes with eigenvalue ratios down to 1e-12 (needles and pancakes, axis-aligned and rotated),
// rank-deficient position covariances inflated by S (augmented_shape), and singular or
// indefinite matrices, placed among random occupied nodes. The oracle is independent of the code
// under test: every occupied node centre x, in long double, x inside when
// (x - c)^T M^-1 (x - c) <= 1 - 1e-3 (a margin far above the oracle's own rounding, so that only
// nodes clearly inside count); along an edge, the same at 257 values of t of the linear
// interpolation of centre and shape (an upper bound of the minimum over t, so a hit found is a
// hit). Wherever the oracle finds a node inside, neither ExactSafetyTest nor
// DistanceFieldSafetyTest may say posable, traversable or sweep-clear.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>
#include <sstream>
#include <vector>

#include "corridor/map/lattice.h"
#include "corridor/safety/safety.h"

namespace corridor {
namespace {

using Rng = std::mt19937_64;
using Mat3L = Eigen::Matrix<long double, 3, 3>;
using Vec3L = Eigen::Matrix<long double, 3, 1>;

constexpr long double kInside = 1.0L - 1e-3L;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Mat3 random_rotation(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// Random occupied nodes (labels "other") on a 24 x 24 x 10 lattice at 2 x 2 x 3 m.
OccupancyMap random_map(Rng& rng, double density) {
  OccupancyMap map(LatticeGeometry{Vec3(0, 0, 0), Vec3(2, 2, 3), NodeIndex{24, 24, 10}});
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (uniform(rng, 0.0, 1.0) < density) map.set_label(NodeId(id), Label::kOther);
  }
  return map;
}

std::vector<Vec3> occupied_positions(const OccupancyMap& map) {
  std::vector<Vec3> out;
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (map.occupied(NodeId(id))) out.push_back(map.geometry().position(NodeId(id)));
  }
  return out;
}

// The Cholesky factor of M in long double, or nothing when M (as stored) is not positive
// definite in long double either: then the set is degenerate and the oracle makes no claim.
struct Factor {
  bool ok = false;
  Eigen::LLT<Mat3L> llt;
};
Factor factor(const Mat3& M) {
  Factor f;
  const Mat3L m = M.cast<long double>();
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() != 0.0L) return f;
  f.llt.compute(m);
  f.ok =
      f.llt.info() == Eigen::Success && f.llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0;
  return f;
}

long double quadratic(const Factor& f, const Vec3& x, const Vec3& c) {
  const Vec3L d = (x - c).cast<long double>();
  const Vec3L y = f.llt.matrixL().solve(d);
  return y.squaredNorm();
}

// An occupied node centre clearly inside the ellipsoid (c, M), with its quadratic form.
struct Hit {
  Vec3 node = Vec3::Zero();
  double q = 0.0;
};
std::optional<Hit> oracle_node(const std::vector<Vec3>& occupied, const Vec3& c, const Mat3& M) {
  const Factor f = factor(M);
  if (!f.ok) return std::nullopt;
  for (const Vec3& x : occupied) {
    if (const long double q = quadratic(f, x, c); q <= kInside) return Hit{x, double(q)};
  }
  return std::nullopt;
}

bool oracle_hit(const std::vector<Vec3>& occupied, const Vec3& c, const Mat3& M) {
  return oracle_node(occupied, c, M).has_value();
}

// Full-precision text of the input, for a bug report.
std::string describe(const Vec3& c, const Mat3& M, const std::optional<Hit>& hit) {
  std::ostringstream s;
  s.precision(17);
  s << "c = [" << c.x() << ", " << c.y() << ", " << c.z() << "]\nM = [";
  for (int r = 0; r < 3; ++r) {
    s << (r ? "; " : "") << M(r, 0) << ", " << M(r, 1) << ", " << M(r, 2);
  }
  s << "]";
  if (hit) {
    s << "\noccupied node centre [" << hit->node.x() << ", " << hit->node.y() << ", "
      << hit->node.z() << "] has (x - c)^T M^-1 (x - c) = " << hit->q << " (long double)";
  }
  return s.str();
}

bool oracle_sweep_hit(const std::vector<Vec3>& occupied, const Vec3& a, const Mat3& M_a,
                      const Vec3& b, const Mat3& M_b) {
  constexpr int kSamples = 257;
  for (int k = 0; k < kSamples; ++k) {
    const double t = double(k) / (kSamples - 1);
    const Mat3 M = (1.0 - t) * M_a + t * M_b;
    if (oracle_hit(occupied, a + t * (b - a), M)) return true;
  }
  return false;
}

// A shape R diag(l) R^T with l = (scale, scale * r1, scale * r2), ratios down to 1e-12.
struct Skewed {
  Mat3 M;
  Mat3 R;  // columns: the axes
  Vec3 l;  // eigenvalues (m^2), before rounding
};
Skewed skewed_shape(Rng& rng, bool rotated) {
  static const double kRatios[] = {1.0, 1e-3, 1e-6, 1e-9, 1e-12};
  const double scale = std::pow(10.0, uniform(rng, 0.0, 3.0));  // semi-axes 1 to 30 m
  Vec3 l(scale, scale * kRatios[rng() % 5], scale * kRatios[rng() % 5]);
  // Any axis may be the long one.
  std::swap(l[0], l[int(rng() % 3)]);
  const Mat3 R = rotated ? random_rotation(rng) : Mat3::Identity();
  Mat3 M = R * l.asDiagonal() * R.transpose();
  M = 0.5 * (M + M.transpose());  // stored exactly symmetric, as the planner's shapes are
  return {M, R, l};
}

// A centre that puts `x` at s times the semi-axis along axis `axis` of the shape, s in [0, 1.2]:
// inside for s < 1, most often with a needle's tip or a pancake's thin side at the node.
Vec3 aimed_centre(Rng& rng, const Skewed& shape, const Vec3& x, int axis) {
  const double s = uniform(rng, 0.0, 1.2);
  return x - s * std::sqrt(shape.l[axis]) * shape.R.col(axis);
}

// augmented_shape of a rank-deficient position covariance: rank 0, 1 or 2, huge or tiny.
Mat3 rank_deficient_augmented(Rng& rng, const Mat3& S) {
  const Mat3 R = random_rotation(rng);
  Vec3 l = Vec3::Zero();
  const int rank = int(rng() % 3);
  for (int r = 0; r < rank; ++r) l[r] = std::pow(10.0, uniform(rng, -12.0, 4.0));
  Mat3 E_X = R * l.asDiagonal() * R.transpose();
  E_X = 0.5 * (E_X + E_X.transpose());
  return augmented_shape(E_X, S);
}

struct Counts {
  int poses = 0, pose_hits = 0, edges = 0, sweep_hits = 0;
};

void check_pose(const ExactSafetyTest& exact, const DistanceFieldSafetyTest& field,
                const std::vector<Vec3>& occupied, const Vec3& c, const Mat3& M, Counts& counts) {
  ++counts.poses;
  const std::optional<Hit> hit = oracle_node(occupied, c, M);
  if (!hit) return;
  ++counts.pose_hits;
  EXPECT_FALSE(exact.posable(c, M)) << "exact test accepts a pose with a node inside\n"
                                    << describe(c, M, hit);
  EXPECT_FALSE(field.posable(c, M)) << "distance-field test accepts a pose with a node inside\n"
                                    << describe(c, M, hit);
  EXPECT_FALSE(field.certainly_posable(c, M)) << describe(c, M, hit);
  EXPECT_TRUE(exact.posability_violation(c, M).has_value()) << describe(c, M, hit);
}

void check_edge(const ExactSafetyTest& exact, const DistanceFieldSafetyTest& field,
                const std::vector<Vec3>& occupied, const Vec3& a, const Mat3& M_a, const Vec3& b,
                const Mat3& M_b, Counts& counts) {
  ++counts.edges;
  if (!oracle_sweep_hit(occupied, a, M_a, b, M_b)) return;
  ++counts.sweep_hits;
  const auto where = [&] {
    std::ostringstream s;
    s << "a = " << a.transpose() << ", b = " << b.transpose() << "\nM_a =\n"
      << M_a << "\nM_b =\n"
      << M_b;
    return s.str();
  };
  EXPECT_FALSE(exact.sweep_clear(a, M_a, b, M_b)) << where();
  EXPECT_FALSE(exact.traversable(a, M_a, b, M_b)) << where();
  EXPECT_FALSE(field.sweep_clear(a, M_a, b, M_b)) << where();
  EXPECT_FALSE(field.traversable(a, M_a, b, M_b)) << where();
  EXPECT_FALSE(field.certainly_sweep_clear(a, M_a, b, M_b)) << where();
}

TEST(NearSingularSafety, SkewedShapesNeverAcceptANodeInside) {
  Rng rng(2024);
  Counts counts;
  for (int m = 0; m < 3; ++m) {
    const OccupancyMap map = random_map(rng, 0.04);
    const std::vector<Vec3> occupied = occupied_positions(map);
    const ExactSafetyTest exact(map);
    const DistanceFieldSafetyTest field(map);
    for (int n = 0; n < 400; ++n) {
      const bool rotated = n % 2 == 1;
      const Skewed shape = skewed_shape(rng, rotated);
      Vec3 c(uniform(rng, 4, 44), uniform(rng, 4, 44), uniform(rng, 3, 24));
      if (n % 3 != 0) {
        // Aimed at an occupied node along the longest (n % 3 == 1) or the shortest axis.
        const Vec3& x = occupied[rng() % occupied.size()];
        Eigen::Index longest = 0, shortest = 0;
        shape.l.maxCoeff(&longest);
        shape.l.minCoeff(&shortest);
        c = aimed_centre(rng, shape, x, int(n % 3 == 1 ? longest : shortest));
      }
      check_pose(exact, field, occupied, c, shape.M, counts);
      // An edge of up to two lattice steps between two skewed shapes (or the same one, or one
      // slightly grown as along a planned edge), from the aimed centre or ending at it.
      const Vec3 other = c + Vec3(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -6, 6));
      Mat3 M_other = skewed_shape(rng, rotated).M;
      if (n % 5 == 0) M_other = shape.M;
      if (n % 5 == 1) M_other = shape.M * (1.0 + 1e-3);
      if (n % 2 == 0) {
        check_edge(exact, field, occupied, c, shape.M, other, M_other, counts);
      } else {
        check_edge(exact, field, occupied, other, M_other, c, shape.M, counts);
      }
    }
  }
  // Enough hits that the check means something.
  EXPECT_GT(counts.pose_hits, counts.poses / 10);
  EXPECT_GT(counts.sweep_hits, counts.edges / 10);
  RecordProperty("poses", counts.poses);
  RecordProperty("pose_hits", counts.pose_hits);
  RecordProperty("edges", counts.edges);
  RecordProperty("sweep_hits", counts.sweep_hits);
}

TEST(NearSingularSafety, RankDeficientCovariancePlusSNeverAcceptsANodeInside) {
  Rng rng(77);
  Counts counts;
  const Mat3 S = safety_shape(Vec3(1.5, 1.5, 1.0));
  const OccupancyMap map = random_map(rng, 0.05);
  const std::vector<Vec3> occupied = occupied_positions(map);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  for (int n = 0; n < 800; ++n) {
    const Vec3 c(uniform(rng, 4, 44), uniform(rng, 4, 44), uniform(rng, 3, 24));
    const Mat3 M = rank_deficient_augmented(rng, S);
    ASSERT_TRUE(M.allFinite()) << n;
    check_pose(exact, field, occupied, c, M, counts);
    if (n % 4 == 0) {
      const Vec3 b = c + Vec3(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -6, 6));
      check_edge(exact, field, occupied, c, M, b, rank_deficient_augmented(rng, S), counts);
    }
  }
  EXPECT_GT(counts.pose_hits, counts.poses / 10);
  EXPECT_GT(counts.sweep_hits, counts.edges / 10);
}

// One of the failures the random cases found before the fix in exact_safety.cc: a needle
// of eigenvalues ~ (463, 4.6e-7, 4.6e-10) m^2 (semi-axes 21.5 m, 0.7 mm and 21 um; positive
// definite, condition 1e12) whose axis passes through the node (12, 36, 9): q = 0.6071, checked
// in exact rational arithmetic. The row spans, from a cofactor inverse, skipped the node, and
// both tests said posable and sweep-clear.
TEST(NearSingularSafety, RegressionNeedleThroughANodeIsNotPosable) {
  OccupancyMap map(LatticeGeometry{Vec3(0, 0, 0), Vec3(2, 2, 3), NodeIndex{24, 24, 10}});
  map.set_label(map.geometry().id(NodeIndex{6, 18, 3}), Label::kOther);  // at (12, 36, 9)
  const Vec3 c(26.214818560880929, 29.396097462555531, 3.0560874180536155);
  Mat3 M;
  M << 332.82811417849496, -154.62486664380668, -139.17175275234004, -154.62486664380668,
      71.835426587502667, 64.656238044812838, -139.17175275234004, 64.656238044812838,
      58.194533350915918;
  const std::vector<Vec3> occupied = occupied_positions(map);
  ASSERT_EQ(occupied.size(), 1u);
  const std::optional<Hit> hit = oracle_node(occupied, c, M);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->q, 0.6071033610941311, 1e-6);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  EXPECT_FALSE(exact.posable(c, M)) << describe(c, M, hit);
  EXPECT_FALSE(field.posable(c, M)) << describe(c, M, hit);
  EXPECT_TRUE(exact.posability_violation(c, M).has_value());
  EXPECT_FALSE(exact.sweep_clear(c, M, c + Vec3(2, 0, 0), M));
  EXPECT_FALSE(exact.sweep_clear(c + Vec3(2, 0, 0), M, c, M));
}

TEST(NearSingularSafety, SingularAndIndefiniteShapesAreNeverSafe) {
  // A flat disc, a line, a point, an indefinite and a non-finite matrix: the tests answer "not
  // safe" (their contract for shapes that are not positive definite), even far from obstacles.
  Rng rng(5);
  const OccupancyMap map = random_map(rng, 0.02);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  const Vec3 c(24, 24, 12);
  const Mat3 R = random_rotation(rng);
  std::vector<Mat3> shapes = {
      Mat3(Vec3(4, 4, 0).asDiagonal()),
      Mat3(Vec3(0, 9, 0).asDiagonal()),
      Mat3::Zero(),
      Mat3(Vec3(4, -1e-9, 4).asDiagonal()),
      Mat3(Vec3(4, 4, -4).asDiagonal()),
      Mat3(Vec3(4, 4, NAN).asDiagonal()),
      Mat3(Vec3(4, INFINITY, 4).asDiagonal()),
  };
  Mat3 flat = R * Vec3(9, 9, 0).asDiagonal() * R.transpose();
  shapes.push_back(0.5 * (flat + flat.transpose()));
  const Mat3 good = Mat3(Vec3(0.01, 0.01, 0.01).asDiagonal());
  for (const Mat3& M : shapes) {
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(M, Eigen::EigenvaluesOnly);
    const bool definite = M.allFinite() && eigen.eigenvalues().minCoeff() > 0.0;
    if (definite) continue;  // rounding made the rotated disc definite: nothing to claim
    EXPECT_FALSE(exact.posable(c, M)) << M;
    EXPECT_FALSE(field.posable(c, M)) << M;
    EXPECT_FALSE(field.certainly_posable(c, M)) << M;
    EXPECT_FALSE(exact.sweep_clear(c, good, c + Vec3(2, 0, 0), M)) << M;
    EXPECT_FALSE(field.sweep_clear(c, M, c + Vec3(2, 0, 0), good)) << M;
    EXPECT_FALSE(field.traversable(c, good, c + Vec3(2, 0, 0), M)) << M;
  }
}

}  // namespace
}  // namespace corridor
