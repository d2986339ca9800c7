#include "corridor/safety/safety.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "corridor/safety/cost.h"
#include "safety/safety_internal.h"

namespace corridor {
namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 unit_vector(Rng& rng) {
  std::normal_distribution<double> normal;
  Vec3 v;
  do {
    v = Vec3(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

Mat3 random_rotation(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// R diag(s^2) R^T with semi-axes s drawn in [lo, hi].
Mat3 random_shape(Rng& rng, double lo, double hi) {
  const Vec3 s(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
  const Mat3 R = random_rotation(rng);
  return R * s.cwiseAbs2().asDiagonal() * R.transpose();
}

Mat3 cholesky_factor(const Mat3& M) { return Eigen::LLT<Mat3>(M).matrixL(); }

// The quadratic form by an explicit inverse: independent of the code under test.
double quadratic(const Vec3& d, const Mat3& M) { return d.dot(M.inverse() * d); }

double swept_value(double t, const Vec3& x, const Vec3& a, const Mat3& M_a, const Vec3& b,
                   const Mat3& M_b) {
  return quadratic(x - (a + t * (b - a)), (1.0 - t) * M_a + t * M_b);
}

struct BruteMinimum {
  double dense = 0.0;    // smallest sampled value: an upper bound of the minimum
  double refined = 0.0;  // after golden-section search around the best sample
};

// Dense sampling of t, then golden-section refinement in the two neighbouring intervals (the
// function is convex, so the minimum lies there).
BruteMinimum brute_minimum(const Vec3& x, const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b, int samples) {
  double best = std::numeric_limits<double>::infinity();
  int best_k = 0;
  for (int k = 0; k < samples; ++k) {
    const double value = swept_value(double(k) / (samples - 1), x, a, M_a, b, M_b);
    if (value < best) {
      best = value;
      best_k = k;
    }
  }
  double lo = std::max(0.0, double(best_k - 1) / (samples - 1));
  double hi = std::min(1.0, double(best_k + 1) / (samples - 1));
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double refined = best;
  for (int iteration = 0; iteration < 80; ++iteration) {
    const double t1 = hi - ratio * (hi - lo);
    const double t2 = lo + ratio * (hi - lo);
    const double f1 = swept_value(t1, x, a, M_a, b, M_b);
    const double f2 = swept_value(t2, x, a, M_a, b, M_b);
    refined = std::min({refined, f1, f2});
    if (f1 < f2) {
      hi = t2;
    } else {
      lo = t1;
    }
  }
  return {best, refined};
}

// A random edge with shapes of varied size and anisotropy, including the degenerate cases the
// planner produces (equal shapes, a zero-length edge, very different shapes).
struct Edge {
  Vec3 a, b;
  Mat3 M_a, M_b;
};

Edge random_edge(Rng& rng, int kind) {
  Edge e;
  e.a = Vec3(uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -5, 5));
  e.b = e.a + 6.0 * unit_vector(rng) * uniform(rng, 0.0, 1.0);
  e.M_a = random_shape(rng, 0.3, 8.0);
  e.M_b = random_shape(rng, 0.3, 8.0);
  switch (kind % 5) {
    case 0:
      e.M_b = e.M_a;
      break;
    case 1:
      e.b = e.a;
      break;
    case 2:
      e.M_b = random_shape(rng, 10.0, 30.0);
      e.M_a = random_shape(rng, 0.1, 0.5);
      break;
    case 3:
      e.M_b = e.M_a + random_shape(rng, 0.01, 0.5);
      break;  // the usual growth
    default:
      break;
  }
  return e;
}

// A point near the swept set: a random multiple (0..2) of a random semi-axis direction of a
// random ellipsoid along the edge, so that about half the points are swept.
Vec3 point_near(Rng& rng, const Edge& e) {
  const double t = uniform(rng, 0.0, 1.0);
  const Mat3 L = cholesky_factor((1.0 - t) * e.M_a + t * e.M_b);
  return e.a + t * (e.b - e.a) + uniform(rng, 0.0, 2.0) * (L * unit_vector(rng));
}

TEST(SweptQuadraticMin, MatchesDenseSamplingOfT) {
  Rng rng(20240601);
  int swept = 0, clear = 0;
  for (int n = 0; n < 2500; ++n) {
    const Edge e = random_edge(rng, n);
    const Vec3 x = point_near(rng, e);
    const BruteMinimum brute = brute_minimum(x, e.a, e.M_a, e.b, e.M_b, 20001);
    const double value = swept_quadratic_min(x, e.a, e.M_a, e.b, e.M_b);
    const double scale = std::max(1.0, brute.refined);
    // Never above a sampled value (it is the minimum), and equal to the refined minimum.
    EXPECT_LE(value, brute.dense + 1e-10 * scale) << n;
    EXPECT_NEAR(value, brute.refined, 1e-8 * scale) << n;
    const EdgeSweep sweep(e.a, e.M_a, e.b, e.M_b);
    ASSERT_TRUE(sweep.valid());
    EXPECT_DOUBLE_EQ(sweep.min_quadratic(x), value);
    if (std::abs(brute.refined - 1.0) > 1e-7) {
      EXPECT_EQ(sweep.contains(x), brute.refined <= 1.0) << n << " " << brute.refined;
      (brute.refined <= 1.0 ? swept : clear)++;
    }
  }
  // Both answers were exercised.
  EXPECT_GT(swept, 500);
  EXPECT_GT(clear, 500);
}

TEST(SweptQuadraticMin, PointInEllipsoidAlongTheEdgeIsSwept) {
  Rng rng(7);
  for (int n = 0; n < 3000; ++n) {
    const Edge e = random_edge(rng, n);
    const double t = uniform(rng, 0.0, 1.0);
    const Mat3 M = (1.0 - t) * e.M_a + t * e.M_b;
    const Vec3 c = e.a + t * (e.b - e.a);
    const Vec3 inside = c + uniform(rng, 0.0, 0.999) * (cholesky_factor(M) * unit_vector(rng));
    ASSERT_LE(quadratic(inside - c, M), 1.0);
    const EdgeSweep sweep(e.a, e.M_a, e.b, e.M_b);
    EXPECT_TRUE(sweep.contains(inside)) << n;
    // The endpoints' quadratic forms bound the minimum from above.
    const Vec3 x = point_near(rng, e);
    const double value = sweep.min_quadratic(x);
    EXPECT_LE(value, quadratic(x - e.a, e.M_a) * (1 + 1e-12) + 1e-12);
    EXPECT_LE(value, quadratic(x - e.b, e.M_b) * (1 + 1e-12) + 1e-12);
    EXPECT_GE(value, 0.0);
  }
}

TEST(SweptQuadraticMin, SweptSetContainsTheConvexHullOfTheEllipsoids) {
  Rng rng(99);
  for (int n = 0; n < 4000; ++n) {
    const Edge e = random_edge(rng, n);
    // Points on the two boundaries: the hull's extreme points, the hardest case.
    const Vec3 p = e.a + cholesky_factor(e.M_a) * unit_vector(rng);
    const Vec3 q = e.b + cholesky_factor(e.M_b) * unit_vector(rng);
    const Vec3 x = p + uniform(rng, 0.0, 1.0) * (q - p);
    EXPECT_LE(swept_quadratic_min(x, e.a, e.M_a, e.b, e.M_b), 1.0 + 1e-9) << n;
  }
}

TEST(SweptQuadraticMin, KnownCases) {
  const Mat3 I = Mat3::Identity();
  // A unit ball sliding along x: the distance to the segment, squared.
  EXPECT_NEAR(swept_quadratic_min(Vec3(2, 3, 0), Vec3(0, 0, 0), I, Vec3(4, 0, 0), I), 9.0, 1e-12);
  EXPECT_NEAR(swept_quadratic_min(Vec3(-2, 0, 0), Vec3(0, 0, 0), I, Vec3(4, 0, 0), I), 4.0, 1e-12);
  // Growing ball of radius sqrt((1 - t) 1 + t 9) at a fixed centre: min at t = 1.
  EXPECT_NEAR(swept_quadratic_min(Vec3(6, 0, 0), Vec3::Zero(), I, Vec3::Zero(), 9.0 * I), 4.0,
              1e-12);
  // Not positive definite: conservatively swept.
  EXPECT_EQ(swept_quadratic_min(Vec3(100, 0, 0), Vec3::Zero(), Mat3::Zero(), Vec3::Zero(), I), 0.0);
  EXPECT_FALSE(EdgeSweep(Vec3::Zero(), I, Vec3::Zero(), -I).valid());
}

TEST(AugmentedShape, ContainsTheMinkowskiSum) {
  Rng rng(3);
  for (int n = 0; n < 500; ++n) {
    Mat3 E = random_shape(rng, 0.0, 5.0);
    if (n % 4 == 0) {  // singular: a rank-one covariance
      const Vec3 v = unit_vector(rng) * uniform(rng, 0.1, 3.0);
      E = v * v.transpose();
    }
    const Mat3 S =
        safety_shape(Vec3(uniform(rng, 0.5, 10), uniform(rng, 0.5, 10), uniform(rng, 0.5, 10)));
    const Mat3 M = augmented_shape(E, S);
    for (int k = 0; k < 200; ++k) {
      const Vec3 v = unit_vector(rng);
      const double minkowski_support = std::sqrt(v.dot(4.0 * E * v)) + std::sqrt(v.dot(S * v));
      EXPECT_GE(std::sqrt(v.dot(M * v)), minkowski_support * (1.0 - 1e-12));
    }
  }
}

TEST(AugmentedShape, EqualityLimits) {
  const Mat3 S = safety_shape(Vec3(8, 8, 6));
  EXPECT_EQ(S, Vec3(64, 64, 36).asDiagonal().toDenseMatrix());
  // E = 0: exactly S.
  EXPECT_EQ(augmented_shape(Mat3::Zero(), S), S);
  // Proportional shapes: the Minkowski sum is itself an ellipsoid, (1 + 2 sqrt(k))^2 S.
  for (const double k : {1e-6, 0.01, 0.25, 1.0, 7.0}) {
    const Mat3 M = augmented_shape(k * S, S);
    EXPECT_TRUE(M.isApprox(std::pow(1.0 + 2.0 * std::sqrt(k), 2) * S, 1e-12)) << k;
  }
  // Two balls: radii add.
  EXPECT_TRUE(augmented_shape(Mat3::Identity() * 4.0, Mat3::Identity() * 9.0)
                  .isApprox(Mat3::Identity() * 49.0, 1e-12));
  // No safety distance: the 2-sigma ellipsoid.
  const Mat3 E = Vec3(1, 2, 3).asDiagonal();
  EXPECT_TRUE(augmented_shape(E, Mat3::Zero()).isApprox(4.0 * E));
  // Tiny E: finite and continuous to S, never smaller than S.
  for (const double tiny : {1e-300, 1e-320, 1e-30, 1e-12}) {
    const Mat3 M = augmented_shape(tiny * Mat3::Identity(), S);
    ASSERT_TRUE(M.allFinite()) << tiny;
    EXPECT_TRUE(M.isApprox(S, 1e-5)) << tiny;
    EXPECT_GE((M - S).diagonal().minCoeff(), 0.0) << tiny;
  }
}

// ---------------------------------------------------------------------------------------------
// Posable and traversable on maps.

LatticeGeometry unit_geometry(int n) { return {Vec3::Zero(), Vec3::Ones(), NodeIndex{n, n, n}}; }

TEST(ExactSafetyTest, PosableAgainstIntegerArithmeticWithInclusiveBoundary) {
  // Semi-axes (4, 3, 2) at node (10, 10, 10), one occupied node at a time: it is inside iff
  // dx^2 / 16 + dy^2 / 9 + dz^2 / 4 <= 1, i.e. 36 dx^2 + 64 dy^2 + 144 dz^2 <= 576 (exact).
  OccupancyMap map(unit_geometry(21));
  const Mat3 M = Vec3(16, 9, 4).asDiagonal();
  const Vec3 c(10, 10, 10);
  int inside = 0, on_boundary = 0;
  for (int dz = -3; dz <= 3; ++dz) {
    for (int dy = -4; dy <= 4; ++dy) {
      for (int dx = -5; dx <= 5; ++dx) {
        const NodeId id = map.geometry().id({10 + dx, 10 + dy, 10 + dz});
        map.set_label(id, Label::kOther);
        const int lhs = 36 * dx * dx + 64 * dy * dy + 144 * dz * dz;
        const bool expected_posable = lhs > 576;
        const ExactSafetyTest exact(map);
        const DistanceFieldSafetyTest field(map);
        EXPECT_EQ(exact.posable(c, M), expected_posable) << dx << " " << dy << " " << dz;
        EXPECT_EQ(field.posable(c, M), expected_posable) << dx << " " << dy << " " << dz;
        EXPECT_EQ(exact.posability_violation(c, M).has_value(), !expected_posable);
        inside += lhs <= 576;
        on_boundary += lhs == 576;
        map.set_label(id, Label::kFree);
      }
    }
  }
  EXPECT_EQ(on_boundary, 6);  // (+-4, 0, 0), (0, +-3, 0), (0, 0, +-2)
  EXPECT_GT(inside, 50);
}

TEST(ExactSafetyTest, OutsideTheLatticeIsFree) {
  OccupancyMap map(unit_geometry(21));
  const Mat3 M = Vec3(16, 9, 4).asDiagonal();
  // An ellipsoid sticking out of an empty lattice, and one entirely outside.
  EXPECT_TRUE(ExactSafetyTest(map).posable(Vec3(0, 0, 0), M));
  EXPECT_TRUE(ExactSafetyTest(map).posable(Vec3(-100, 10, 10), M));
  // A centre outside the lattice still sees the occupied nodes inside it.
  map.set_label(map.geometry().id({0, 10, 10}), Label::kBuilding);
  const ExactSafetyTest exact(map);
  EXPECT_FALSE(exact.posable(Vec3(-3, 10, 10), M));
  EXPECT_FALSE(exact.posable(Vec3(-4, 10, 10), M));  // on the boundary
  EXPECT_TRUE(exact.posable(Vec3(-4.5, 10, 10), M));
  const DistanceFieldSafetyTest field(map);
  EXPECT_FALSE(field.posable(Vec3(-4, 10, 10), M));
  EXPECT_TRUE(field.posable(Vec3(-4.5, 10, 10), M));
  EXPECT_TRUE(field.posable(Vec3(-100, 10, 10), M));
}

TEST(ExactSafetyTest, ViolationNamesTheDeepestNodeAndTheMissingClearance) {
  const Mat3 ball = Mat3::Identity() * 16.0;  // radius 4
  const Mat3 M = Vec3(16, 9, 4).asDiagonal();
  const Vec3 c(10, 10, 10);
  // The test indexes the map when built: one map per case.
  const auto violation = [&](std::vector<NodeIndex> occupied, const Mat3& shape) {
    OccupancyMap map(unit_geometry(21));
    for (const NodeIndex& n : occupied) map.set_label(map.geometry().id(n), Label::kBuilding);
    return ExactSafetyTest(map).posability_violation(c, shape);
  };
  EXPECT_FALSE(violation({}, ball).has_value());
  // 3 m away: 1 m missing; 2 m away: 2 m missing, the deeper.
  auto v = violation({{13, 10, 10}, {10, 12, 10}}, ball);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->obstacle, (NodeIndex{10, 12, 10}));
  EXPECT_NEAR(v->clearance_missing, 2.0, 1e-12);
  // Anisotropic: along z the semi-axis is 2, the node 1 m above is 1 m short.
  v = violation({{10, 10, 11}}, M);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->clearance_missing, 1.0, 1e-12);
  // Along a diagonal: (2, 2, 0) has q = 4/16 + 4/9, so its ray leaves at |d| / sqrt(q).
  v = violation({{12, 12, 10}}, M);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->clearance_missing, std::sqrt(8.0) * (1.0 / std::sqrt(0.25 + 4.0 / 9.0) - 1.0),
              1e-12);
  // On the boundary: violated, nothing missing.
  v = violation({{10, 10, 12}}, M);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->clearance_missing, 0.0);
  // At the centre: the smallest semi-axis.
  v = violation({{10, 10, 10}, {10, 10, 12}}, M);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->obstacle, (NodeIndex{10, 10, 10}));
  EXPECT_NEAR(v->clearance_missing, 2.0, 1e-12);
  // A shape that is not positive definite is never posable.
  OccupancyMap empty(unit_geometry(21));
  const ExactSafetyTest exact(empty);
  EXPECT_FALSE(exact.posable(c, Mat3::Zero()));
  EXPECT_FALSE(exact.traversable(c, -M, c, M));
  EXPECT_TRUE(exact.traversable(c, M, c + Vec3(1, 0, 0), M));
}

TEST(ExactSafetyTest, SweepCatchesAnObstacleBetweenPosableEnds) {
  // A thin pole between two ends, each posable: only the sweep sees it.
  OccupancyMap map(unit_geometry(21));
  map.set_label(map.geometry().id({10, 12, 10}), Label::kBuilding);
  const Mat3 M = Mat3::Identity() * 2.25;  // radius 1.5
  const Vec3 a(6, 11, 10), b(14, 11, 10);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  EXPECT_TRUE(exact.posable(a, M));
  EXPECT_TRUE(exact.posable(b, M));
  EXPECT_FALSE(exact.sweep_clear(a, M, b, M));
  EXPECT_FALSE(exact.traversable(a, M, b, M));
  EXPECT_FALSE(field.traversable(a, M, b, M));
  // Radius 0.9 < 1: clear.
  const Mat3 small = Mat3::Identity() * 0.81;
  EXPECT_TRUE(exact.traversable(a, small, b, small));
  EXPECT_TRUE(field.traversable(a, small, b, small));
}

// Occupied nodes standing for cells (OccupancyMap::occupied_cell_half_extent, conservative city
// voxelization): a pose or an edge reported safe keeps its ellipsoid off every point of every
// occupied cell. Checked against points sampled over the closed cells (11^3 each, boundary
// included) with the quadratic form by an explicit inverse; and point maps keep today's answers.
TEST(SafetyTests, CellsAreKeptOffEveryPointOfAnOccupiedCell) {
  const LatticeGeometry g{Vec3::Zero(), Vec3(2.0, 2.0, 1.5), NodeIndex{15, 15, 15}};
  OccupancyMap map(g);
  const NodeIndex obstacle{7, 7, 7};
  map.set_label(g.id(obstacle), Label::kBuilding);
  OccupancyMap points = map;
  const Vec3 h = 0.5 * g.resolution;
  map.set_occupied_cell_half_extent(h);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  const ExactSafetyTest exact_points(points);
  const Vec3 centre = g.position(obstacle);
  std::vector<Vec3> cell_points;
  for (int a = 0; a <= 10; ++a) {
    for (int b = 0; b <= 10; ++b) {
      for (int c = 0; c <= 10; ++c) {
        cell_points.push_back(centre - h + Vec3(a, b, c).cwiseProduct(2.0 * h) / 10.0);
      }
    }
  }
  Rng rng(20261218);
  int posable = 0, widened_only = 0, swept_clear = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Mat3 M = random_shape(rng, 0.5, 4.0);
    const Vec3 c = centre + Vec3(uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, -8, 8));
    const bool safe = exact.posable(c, M);
    EXPECT_EQ(field.posable(c, M), safe) << "trial " << trial;
    if (safe) {
      ++posable;
      for (const Vec3& x : cell_points) ASSERT_GT(quadratic(x - c, M), 1.0) << "trial " << trial;
    }
    // The point map accepts everything the cell map does, and more.
    if (safe) {
      EXPECT_TRUE(exact_points.posable(c, M));
    }
    if (!safe && exact_points.posable(c, M)) ++widened_only;
    // Edges: sampled t in [0, 1] with M(t) interpolated, every cell point outside.
    const Mat3 M_b = random_shape(rng, 0.5, 4.0);
    const Vec3 d = c + Vec3(uniform(rng, -6, 6), uniform(rng, -6, 6), uniform(rng, -6, 6));
    const bool sweep = exact.sweep_clear(c, M, d, M_b);
    EXPECT_EQ(field.sweep_clear(c, M, d, M_b), sweep) << "trial " << trial;
    if (sweep) {
      ++swept_clear;
      for (int s = 0; s <= 40; ++s) {
        const double t = s / 40.0;
        const Mat3 Mt = (1.0 - t) * M + t * M_b;
        const Vec3 ct = (1.0 - t) * c + t * d;
        for (const Vec3& x : cell_points) {
          ASSERT_GT(quadratic(x - ct, Mt), 1.0) << "trial " << trial << " t " << t;
        }
      }
    }
  }
  EXPECT_GT(posable, 500);
  EXPECT_GT(widened_only, 50);  // the cells make a difference
  EXPECT_GT(swept_clear, 300);
  // A unit ball 2.2 m from the node along x: clear of the node, but it meets the cell (1 m
  // half-width along x): not posable with cells, posable as points.
  const Mat3 ball = Mat3::Identity();
  EXPECT_TRUE(exact_points.posable(centre + Vec3(2.2, 0, 0), ball));
  EXPECT_FALSE(exact.posable(centre + Vec3(1.9, 0, 0), ball));
  EXPECT_FALSE(field.posable(centre + Vec3(1.9, 0, 0), ball));
  // Zero half-extent is exactly the point test (cell_widened_shape returns M unchanged).
  EXPECT_EQ(cell_widened_shape(ball, Vec3::Zero(), 1.0), ball);
}

TEST(DistanceFieldSafetyTest, FastAnswersAreTightButNeverWrong) {
  // One obstacle sqrt(5) m from the centre node; balls just smaller and just larger.
  OccupancyMap map(unit_geometry(21));
  map.set_label(map.geometry().id({12, 11, 10}), Label::kBuilding);
  const ExactSafetyTest exact(map);
  const DistanceFieldSafetyTest field(map);
  const Vec3 c(10, 10, 10);
  const double d = std::sqrt(5.0);
  const Mat3 smaller = Mat3::Identity() * std::pow(d * (1.0 - 1e-4), 2);
  const Mat3 larger = Mat3::Identity() * std::pow(d * (1.0 + 1e-4), 2);
  EXPECT_TRUE(exact.posable(c, smaller));
  EXPECT_FALSE(exact.posable(c, larger));
  // Each fast test answers its own side and stays silent on the other.
  EXPECT_TRUE(field.certainly_posable(c, smaller));
  EXPECT_FALSE(field.certainly_not_posable(c, smaller));
  EXPECT_FALSE(field.certainly_posable(c, larger));
  EXPECT_TRUE(field.certainly_not_posable(c, larger));
  EXPECT_TRUE(field.posable(c, smaller));
  EXPECT_FALSE(field.posable(c, larger));
  // Along an edge past the obstacle: the ends are nodes at clearance sqrt(5) and sqrt(2), so
  // (sqrt(5) + sqrt(2) - 1) / 2 bounds the clearance of the unit segment from below.
  const Vec3 b(11, 10, 10);
  const double bound = (d + std::sqrt(2.0) - 1.0) / 2.0;
  EXPECT_NEAR(field.segment_clearance(c, b), bound, 1e-5);
  const Mat3 inside_bound = Mat3::Identity() * std::pow(bound * (1.0 - 1e-4), 2);
  EXPECT_TRUE(field.certainly_sweep_clear(c, inside_bound, b, inside_bound));
  EXPECT_TRUE(exact.sweep_clear(c, inside_bound, b, inside_bound));
  const Mat3 beyond_bound = Mat3::Identity() * std::pow(bound * (1.0 + 1e-4), 2);
  EXPECT_FALSE(field.certainly_sweep_clear(c, beyond_bound, b, beyond_bound));
}

// A map like the benchmark's, smaller: flat ground, random boxes, a sprinkle of trees.
OccupancyMap random_city(Rng& rng, int nx, int ny, int nz) {
  OccupancyMap map({Vec3(-10, -20, 0), Vec3(2, 2, 3), NodeIndex{nx, ny, nz}});
  apply_flat_terrain(map, 0.0);
  const Vec3 extent = map.geometry().resolution.cwiseProduct(Vec3(nx - 1, ny - 1, nz - 1));
  const int boxes = int(uniform(rng, 3, 7));
  for (int b = 0; b < boxes; ++b) {
    const Vec3 size(uniform(rng, 2, 20), uniform(rng, 2, 20), uniform(rng, 5, 30));
    const Vec3 min =
        map.geometry().origin + Vec3(uniform(rng, 0, extent.x()), uniform(rng, 0, extent.y()), 0.0);
    apply_box(map, {min, min + size, Label::kBuilding});
  }
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (uniform(rng, 0, 1) < 0.002) map.set_label(NodeId(id), Label::kOther);
  }
  return map;
}

// Whole-map references: every occupied node, no bounding box, no pre-rejection.
double brute_posable_margin(const OccupancyMap& map, const Vec3& c, const Mat3& M) {
  double smallest = std::numeric_limits<double>::infinity();
  const Mat3 M_inv = M.inverse();
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (!map.occupied(NodeId(id))) continue;
    const Vec3 d = map.geometry().position(NodeId(id)) - c;
    smallest = std::min(smallest, d.dot(M_inv * d));
  }
  return smallest;
}

double brute_sweep_margin(const OccupancyMap& map, const Edge& e) {
  const EdgeSweep sweep(e.a, e.M_a, e.b, e.M_b);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (!map.occupied(NodeId(id))) continue;
    smallest = std::min(smallest, sweep.min_quadratic(map.geometry().position(NodeId(id))));
  }
  return smallest;
}

// A free node and a shape like the planner's: S from a random safety distance, E random.
Edge random_map_edge(Rng& rng, const OccupancyMap& map, int kind) {
  const LatticeGeometry& g = map.geometry();
  Edge e;
  NodeIndex n;
  do {
    n = {int(uniform(rng, 0, g.size.i)), int(uniform(rng, 0, g.size.j)),
         int(uniform(rng, 1, g.size.k))};
  } while (map.occupied(n));
  NodeIndex m = n;
  const int reach = kind % 4 == 0 ? 6 : 1;  // mostly neighbours, some line-of-sight jumps
  do {
    m = {n.i + int(uniform(rng, -reach, reach + 1)), n.j + int(uniform(rng, -reach, reach + 1)),
         n.k + int(uniform(rng, -reach, reach + 1))};
  } while (!g.contains(m) || m == n);
  e.a = g.position(n);
  e.b = g.position(m);
  const Mat3 S = safety_shape(Vec3(uniform(rng, 1, 8), uniform(rng, 1, 8), uniform(rng, 1, 6)));
  const double sigma = uniform(rng, 0.0, 3.0);
  e.M_a = augmented_shape(random_shape(rng, 0.0, sigma), S);
  e.M_b = kind % 3 == 0 ? augmented_shape(random_shape(rng, 0.0, 2.0 * sigma), S)
                        : e.M_a + 4.0 * random_shape(rng, 0.0, 0.5);
  return e;
}

TEST(SafetyTests, FastPathNeverAcceptsWhatTheExactTestRejects) {
  Rng rng(11);
  int cases = 0, fast_posable = 0, fast_sweep = 0, exact_traversable = 0, exact_blocked = 0;
  int fast_not_posable = 0;
  for (int map_index = 0; map_index < 6; ++map_index) {
    const OccupancyMap map = random_city(rng, 40, 40, 12);
    const ExactSafetyTest exact(map);
    const DistanceFieldSafetyTest field(map);
    for (int n = 0; n < 600; ++n, ++cases) {
      const Edge e = random_map_edge(rng, map, n);
      const bool exact_posable_a = exact.posable(e.a, e.M_a);
      const bool exact_sweep = exact.sweep_clear(e.a, e.M_a, e.b, e.M_b);
      const bool exact_traverse = exact.traversable(e.a, e.M_a, e.b, e.M_b);
      if (field.certainly_posable(e.a, e.M_a)) {
        ++fast_posable;
        EXPECT_TRUE(exact_posable_a) << cases;
      }
      if (field.certainly_sweep_clear(e.a, e.M_a, e.b, e.M_b)) {
        ++fast_sweep;
        EXPECT_TRUE(exact_sweep) << cases;
      }
      if (field.certainly_not_posable(e.a, e.M_a)) {
        ++fast_not_posable;
        EXPECT_FALSE(exact_posable_a) << cases;
      }

      EXPECT_EQ(field.posable(e.a, e.M_a), exact_posable_a) << cases;
      EXPECT_EQ(field.sweep_clear(e.a, e.M_a, e.b, e.M_b), exact_sweep) << cases;
      EXPECT_EQ(field.traversable(e.a, e.M_a, e.b, e.M_b), exact_traverse) << cases;
      (exact_traverse ? exact_traversable : exact_blocked)++;

      // The exact test against every occupied node of the map (outside a rounding band).
      const double posable_margin = brute_posable_margin(map, e.a, e.M_a);
      if (std::abs(posable_margin - 1.0) > 1e-9) {
        EXPECT_EQ(exact_posable_a, posable_margin > 1.0) << cases;
      }
      const double sweep_margin = brute_sweep_margin(map, e);
      if (std::abs(sweep_margin - 1.0) > 1e-9) {
        EXPECT_EQ(exact_sweep, sweep_margin > 1.0) << cases;
      }
      // The sweep contains both ends.
      if (exact_sweep) {
        EXPECT_TRUE(exact_posable_a);
        EXPECT_TRUE(exact.posable(e.b, e.M_b));
      }
    }
  }
  // The cases exercise both answers, and the fast path answers a good share of the safe ones.
  RecordProperty("cases", cases);
  RecordProperty("fast_posable", fast_posable);
  RecordProperty("fast_not_posable", fast_not_posable);
  RecordProperty("fast_sweep_clear", fast_sweep);
  EXPECT_GT(exact_traversable, cases / 5);
  EXPECT_GT(exact_blocked, cases / 5);
  EXPECT_GT(fast_sweep, exact_traversable / 4);
  EXPECT_GT(fast_posable, exact_traversable / 4);
  EXPECT_GT(fast_not_posable, exact_blocked / 10);
}

// ---------------------------------------------------------------------------------------------
// Distance field.

double brute_clearance(const OccupancyMap& map, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    if (map.occupied(NodeId(id))) {
      best = std::min(best, (map.geometry().position(NodeId(id)) - p).norm());
    }
  }
  return best;
}

TEST(DistanceField, MatchesBruteForceOnRandomAnisotropicMaps) {
  Rng rng(5);
  for (const double density : {0.0, 0.003, 0.02, 0.2}) {
    for (int trial = 0; trial < 3; ++trial) {
      OccupancyMap map({Vec3(uniform(rng, -5, 5), uniform(rng, -5, 5), 0.0), Vec3(1.5, 2.0, 3.0),
                        NodeIndex{13, 9, 7}});
      for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
        if (uniform(rng, 0, 1) < density) map.set_label(NodeId(id), Label::kBuilding);
      }
      const DistanceFieldSafetyTest field(map);
      for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
        const double expected = brute_clearance(map, map.geometry().position(NodeId(id)));
        const double got = field.clearance(NodeId(id));
        if (std::isinf(expected)) {
          EXPECT_TRUE(std::isinf(got));
          continue;
        }
        EXPECT_LE(got, expected * (1.0 + 1e-12));
        EXPECT_NEAR(got, expected, 1e-6 * std::max(1.0, expected));
      }
      // clearance_at is a lower bound anywhere, in the lattice or outside it.
      for (int k = 0; k < 200; ++k) {
        const Vec3 p(uniform(rng, -15, 30), uniform(rng, -15, 30), uniform(rng, -5, 25));
        const double expected = brute_clearance(map, p);
        EXPECT_LE(field.clearance_at(p), expected) << p.transpose();
        const Vec3 q(uniform(rng, -15, 30), uniform(rng, -15, 30), uniform(rng, -5, 25));
        double along = std::numeric_limits<double>::infinity();
        for (int s = 0; s <= 200; ++s)
          along = std::min(along, brute_clearance(map, p + (q - p) * (s / 200.0)));
        EXPECT_LE(field.segment_clearance(p, q), along + 1e-12);
      }
    }
  }
}

TEST(DistanceField, SingleObstacleGivesEuclideanDistance) {
  OccupancyMap map({Vec3::Zero(), Vec3(2, 2, 3), NodeIndex{31, 17, 11}});
  map.set_label(map.geometry().id({4, 9, 3}), Label::kOther);
  const DistanceFieldSafetyTest field(map);
  const Vec3 obstacle(8, 18, 9);
  for (std::size_t id = 0; id < map.geometry().node_count(); ++id) {
    EXPECT_NEAR(field.clearance(NodeId(id)),
                (map.geometry().position(NodeId(id)) - obstacle).norm(), 1e-5);
  }
}

// Rows longer than a word of the exact test's occupancy bits (and a map wider than 65 535
// nodes, where the field keeps 8-byte sites): the scans cross word boundaries, the field and
// the exact test still agree with the brute force.
TEST(DistanceField, LongRowsMatchTheBruteForce) {
  for (const int width : {200, 65'541}) {
    OccupancyMap map({Vec3(-3, 0, 0), Vec3(1.0, 2.0, 3.0), NodeIndex{width, 3, 4}});
    const LatticeGeometry& g = map.geometry();
    Rng rng{std::uint64_t(width)};
    std::vector<Vec3> occupied;
    // Clusters at the word boundaries (63, 64, 127, 128 ...) and a few far apart.
    for (const int i : {0, 62, 63, 64, 65, 127, 128, 191, width - 1}) {
      const NodeId id = g.id({i, int(rng() % 3), int(rng() % 4)});
      map.set_label(id, Label::kBuilding);
      occupied.push_back(g.position(id));
    }
    const auto brute = [&](const Vec3& p) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& o : occupied) best = std::min(best, (o - p).norm());
      return best;
    };
    const DistanceFieldSafetyTest field(map);
    const ExactSafetyTest exact(map);
    int posable = 0, blocked = 0;
    for (int sample = 0; sample < 3000; ++sample) {
      const int i = int(rng() % std::uint64_t(sample < 1500 ? std::min(width, 260) : width));
      const NodeIndex n{i, int(rng() % 3), int(rng() % 4)};
      const Vec3 p = g.position(n);
      const double expected = brute(p);
      const double got = field.clearance(g.id(n));
      ASSERT_LE(got, expected * (1.0 + 1e-12)) << i;
      ASSERT_NEAR(got, expected, 1e-6 * std::max(1.0, expected)) << i;
      // A sphere of radius r is posable iff every occupied node is farther than r.
      const double r = uniform(rng, 0.5, 40.0);
      const Mat3 M = (r * r) * Mat3::Identity();
      const bool expected_posable = expected > r * (1.0 + 1e-9);
      if (std::abs(expected - r) < 1e-6 * r) continue;
      ASSERT_EQ(exact.posable(p, M), expected_posable) << i << " r " << r;
      ASSERT_EQ(field.posable(p, M), expected_posable) << i << " r " << r;
      (expected_posable ? posable : blocked) += 1;
    }
    EXPECT_GT(posable, 300);
    EXPECT_GT(blocked, 300);
  }
}

TEST(EigenvalueBounds, AreValidAndTight) {
  Rng rng(17);
  for (int n = 0; n < 20000; ++n) {
    Mat3 M = random_shape(rng, 0.1, 10.0);
    if (n % 3 == 0) {  // a double eigenvalue
      const double s = uniform(rng, 0.1, 10.0);
      const Mat3 R = random_rotation(rng);
      M = R * Vec3(s * s, s * s, uniform(rng, 0.01, s * s)).asDiagonal() * R.transpose();
    }
    if (n % 7 == 0) M = Mat3::Identity() * uniform(rng, 0.1, 100.0);
    const Vec3 eigenvalues = Eigen::SelfAdjointEigenSolver<Mat3>(M).eigenvalues();
    const double bound = safety_internal::lambda_max_upper_bound(M);
    EXPECT_GE(bound, eigenvalues(2)) << n;
    // Wolkowicz-Styan is at worst 4/3 of lambda_max for a positive semidefinite matrix.
    EXPECT_LE(bound, eigenvalues(2) * (4.0 / 3.0 + 1e-9)) << n;
    // The ball tests are exact up to their 1e-9 margin, on both sides of the answer.
    const double big = std::sqrt(eigenvalues(2)), small = std::sqrt(eigenvalues(0));
    EXPECT_TRUE(safety_internal::shape_inside_ball(M, big * (1.0 + 1e-8))) << n;
    EXPECT_FALSE(safety_internal::shape_inside_ball(M, big * (1.0 - 1e-12))) << n;
    EXPECT_TRUE(safety_internal::ball_inside_shape(M, small * (1.0 - 1e-8))) << n;
    EXPECT_FALSE(safety_internal::ball_inside_shape(M, small * (1.0 + 1e-12))) << n;
  }
  // The smaller eigenvalues equal: Wolkowicz-Styan is exact.
  EXPECT_NEAR(safety_internal::lambda_max_upper_bound(Vec3(144, 100, 100).asDiagonal()), 144.0,
              1e-9);
  EXPECT_FALSE(safety_internal::shape_inside_ball(Mat3::Identity(), 0.0));
  EXPECT_FALSE(safety_internal::ball_inside_shape(-Mat3::Identity(), 0.0));
}

// ---------------------------------------------------------------------------------------------
// Cost.

TEST(FrustumVolume, MatchesSimpsonIntegrationOfTheCrossSection) {
  Rng rng(23);
  for (int n = 0; n < 200; ++n) {
    const Vec2 A(uniform(rng, 0, 10), uniform(rng, 0, 10));
    const Vec2 B(uniform(rng, 0, 10), uniform(rng, 0, 10));
    const double L = uniform(rng, 0, 20);
    const int intervals = 1000;
    double sum = 0.0;
    for (int k = 0; k <= intervals; ++k) {
      const double s = double(k) / intervals;
      const Vec2 axes = A + s * (B - A);
      const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      sum += weight * std::numbers::pi * axes.x() * axes.y();
    }
    const double simpson = sum * L / (3.0 * intervals);
    EXPECT_NEAR(frustum_volume(L, A, B), simpson, 1e-9 * std::max(1.0, simpson));
  }
  // Cylinder and cone.
  EXPECT_NEAR(frustum_volume(5.0, Vec2(3, 2), Vec2(3, 2)), std::numbers::pi * 3 * 2 * 5, 1e-12);
  EXPECT_NEAR(frustum_volume(5.0, Vec2(3, 2), Vec2(0, 0)), std::numbers::pi * 3 * 2 * 5 / 3.0,
              1e-12);
}

TEST(ProjectedSemiAxes, KnownCases) {
  Rng rng(29);
  for (int n = 0; n < 20; ++n) {
    const Vec2 sphere = projected_semi_axes(Mat3::Identity() * 9.0, unit_vector(rng));
    EXPECT_NEAR(sphere.x(), 3.0, 1e-12);
    EXPECT_NEAR(sphere.y(), 3.0, 1e-12);
  }
  const Mat3 M = Vec3(25, 9, 4).asDiagonal();  // semi-axes 5, 3, 2
  const auto expect_axes = [&](const Vec3& u, double major, double minor) {
    const Vec2 axes = projected_semi_axes(M, u);
    EXPECT_NEAR(axes.x(), major, 1e-12) << u.transpose();
    EXPECT_NEAR(axes.y(), minor, 1e-12) << u.transpose();
  };
  expect_axes(Vec3::UnitX(), 3, 2);
  expect_axes(-Vec3::UnitX(), 3, 2);
  expect_axes(Vec3::UnitY() * 7.0, 5, 2);  // the length of u does not matter
  expect_axes(Vec3::UnitZ(), 5, 3);
}

TEST(ProjectedSemiAxes, MatchesTheShadowOfSampledSurfacePoints) {
  Rng rng(31);
  // Fibonacci sphere: near-uniform surface samples.
  const int points = 20000;
  std::vector<Vec3> sphere(points);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < points; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / points;
    const double r = std::sqrt(1.0 - z * z);
    sphere[k] = Vec3(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  for (int n = 0; n < 10; ++n) {
    const Mat3 M = random_shape(rng, 1.0, 8.0);
    const Vec3 u = unit_vector(rng);
    // A basis of the plane by Gram-Schmidt of a random vector.
    const Vec3 r = unit_vector(rng);
    const Vec3 e1 = (r - r.dot(u) * u).normalized();
    const Vec3 e2 = u.cross(e1);
    const Mat3 L = cholesky_factor(M);
    std::vector<Vec2> shadow(points);
    double major = 0.0;
    for (int k = 0; k < points; ++k) {
      const Vec3 x = L * sphere[k];
      shadow[k] = Vec2(x.dot(e1), x.dot(e2));
      major = std::max(major, shadow[k].norm());
    }
    // The minor semi-axis is the smallest width: the minimum over directions of the support.
    double minor = std::numeric_limits<double>::infinity();
    for (int d = 0; d < 720; ++d) {
      const double angle = std::numbers::pi * d / 720.0;
      const Vec2 w(std::cos(angle), std::sin(angle));
      double support = 0.0;
      for (const Vec2& p : shadow) support = std::max(support, p.dot(w));
      minor = std::min(minor, support);
    }
    const Vec2 axes = projected_semi_axes(M, u);
    EXPECT_NEAR(axes.x(), major, 2e-3 * major) << n;
    EXPECT_NEAR(axes.y(), minor, 2e-3 * major) << n;
    EXPECT_GE(axes.x(), axes.y());
  }
}

TEST(TubeVolumeCost, HeuristicIsAdmissibleAndConsistent) {
  const Vec3 safety(8, 8, 6);
  const TubeVolumeCost cost(safety);
  const double cross_section = std::numbers::pi * 8 * 6;
  EXPECT_NEAR(cost.smallest_cross_section(), cross_section, 1e-12);
  EXPECT_NEAR(cost.heuristic(Vec3(3, 4, 0), Vec3::Zero()), cross_section * 5.0, 1e-9);
  const Mat3 S = safety_shape(safety);
  // Known edges at E = 0: along z the shadow is (8, 8); along x it is (8, 6), the heuristic's.
  EXPECT_NEAR(cost.edge_cost(Vec3::Zero(), S, Vec3(0, 0, 3), S), std::numbers::pi * 64 * 3, 1e-9);
  EXPECT_NEAR(cost.edge_cost(Vec3::Zero(), S, Vec3(2, 0, 0), S), cross_section * 2, 1e-9);
  EXPECT_EQ(cost.edge_cost(Vec3::Ones(), S, Vec3::Ones(), S), 0.0);
  Rng rng(37);
  for (int n = 0; n < 5000; ++n) {
    const Mat3 M_a = augmented_shape(random_shape(rng, 0.0, 4.0), S);
    const Mat3 M_b = augmented_shape(random_shape(rng, 0.0, 4.0), S);
    const Vec3 a(uniform(rng, -50, 50), uniform(rng, -50, 50), uniform(rng, 0, 40));
    const Vec3 b = a + unit_vector(rng) * uniform(rng, 0.0, 10.0);
    const Vec3 goal(uniform(rng, -50, 50), uniform(rng, -50, 50), uniform(rng, 0, 40));
    const double c = cost.edge_cost(a, M_a, b, M_b);
    EXPECT_GE(c, 0.0);
    EXPECT_GE(c, cost.heuristic(a, goal) - cost.heuristic(b, goal) - 1e-9 * (1.0 + c)) << n;
    EXPECT_GE(c, cross_section * (b - a).norm() * (1.0 - 1e-12)) << n;
    // Monotone in both shapes (the planner's floor before propagating: the end shape contains
    // S, so the edge costs at least the one ending in S).
    EXPECT_LE(cost.edge_cost(a, M_a, b, S), c * (1.0 + 1e-12)) << n;
    EXPECT_LE(cost.edge_cost(a, S, b, M_b), c * (1.0 + 1e-12)) << n;
    const Mat3 grown = M_b + random_shape(rng, 0.0, 1.0);
    EXPECT_GE(cost.edge_cost(a, M_a, b, grown), c * (1.0 - 1e-12)) << n;
  }
}

}  // namespace
}  // namespace corridor
