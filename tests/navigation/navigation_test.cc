#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "corridor/navigation/navigation_model.h"

// Every reference below is computed independently of the filter: closed forms of the discrete
// recursion, a doubling algorithm for the periodic Riccati equation, the textbook batch Kalman
// update, and finite differences of the measurement functions.

namespace corridor {
namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using MatX = Eigen::MatrixXd;

double relative_error(const MatX& actual, const MatX& expected) {
  return (actual - expected).norm() / expected.norm();
}

template <int N>
NavMatrix<N> random_spd(std::mt19937& rng, double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  NavMatrix<N> a;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) a(r, c) = normal(rng);
  }
  return scale * (a * a.transpose() + NavMatrix<N>::Identity());
}

// Per axis P0 = [p0 c0; c0 v0] with a different prior on each axis.
Mat6 correlated_prior() {
  Mat6 p = Mat6::Zero();
  const double pos[3] = {4.0, 2.25, 9.0};
  const double vel[3] = {0.16, 0.25, 0.04};
  const double cov[3] = {0.3, -0.2, 0.1};
  for (int a = 0; a < 3; ++a) {
    p(a, a) = pos[a];
    p(a + 3, a + 3) = vel[a];
    p(a, a + 3) = p(a + 3, a) = cov[a];
  }
  return p;
}

// sum_{k=0}^{n-1} k^2
double sum_of_squares(int n) { return double(n - 1) * n * (2.0 * n - 1.0) / 6.0; }

TEST(NavigationFilter, InsOnlyMatchesTheClosedFormOfTheDiscreteRecursion) {
  NavigationParams params;
  params.accel_std = 0.7;
  const double q = params.accel_std * params.accel_std;
  const NavigationFilter<6> filter(params);
  for (const double h : {0.1, 0.0873}) {
    const int n = 137;
    const Mat6 p0 = correlated_prior();
    Mat6 P = p0;
    std::vector<ScalarMeasurement> scratch;
    SubStep s;
    s.h = h;
    for (int i = 1; i <= n; ++i) {
      s.index = i;
      filter.step(NavigationMode::kIns, s, P, scratch);
    }
    // Phi^n P0 Phi^nT + sum_k Phi^k Q Phi^kT with Phi^k = [1 kh; 0 1], Q = diag(0, q h).
    const double t = n * h;
    for (int a = 0; a < 3; ++a) {
      const double pp = p0(a, a), cc = p0(a, a + 3), vv = p0(a + 3, a + 3);
      const double position = pp + 2 * t * cc + t * t * vv + q * h * h * h * sum_of_squares(n);
      const double cross = cc + t * vv + q * h * h * n * (n - 1) / 2.0;
      const double velocity = vv + n * q * h;
      EXPECT_NEAR(P(a, a), position, 1e-9 * position);
      EXPECT_NEAR(P(a, a + 3), cross, 1e-9 * std::abs(cross));
      EXPECT_NEAR(P(a + 3, a), cross, 1e-9 * std::abs(cross));
      EXPECT_NEAR(P(a + 3, a + 3), velocity, 1e-9 * velocity);
    }
    // Axes never mix.
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        if (r % 3 != c % 3) {
          EXPECT_EQ(P(r, c), 0.0) << r << "," << c;
        }
      }
    }
  }
}

TEST(NavigationFilter, BiasStateMatchesTheClosedFormOfTheDiscreteRecursion) {
  NavigationParams params;
  params.bias_state = true;
  params.accel_std = 1.0;
  params.bias_walk_std = 0.6;
  params.initial_bias_std = 0.05;
  const double q = 1.0, w = 0.36, b0 = 0.05 * 0.05, p0 = 4.0, v0 = 0.16;
  const NavigationFilter<9> filter(params);
  Mat9 P = filter.initial_covariance(Vec3::Constant(2.0), Vec3::Constant(0.4));
  EXPECT_DOUBLE_EQ(P(8, 8), b0);
  const double h = 0.1;
  const int n = 80;
  std::vector<ScalarMeasurement> scratch;
  SubStep s;
  s.h = h;
  for (int i = 1; i <= n; ++i) {
    s.index = i;
    filter.step(NavigationMode::kIns, s, P, scratch);
  }
  // Per axis Phi = I + F h = [1 h 0; 0 1 -h; 0 0 1], so Phi^k = [1, kh, -h^2 k(k-1)/2; 0, 1, -kh;
  // 0, 0, 1]. Noise q h enters V and w h enters b at every step.
  double position = p0 + std::pow(n * h, 2) * v0 + std::pow(h * h * n * (n - 1) / 2.0, 2) * b0;
  double velocity = v0 + std::pow(n * h, 2) * b0;
  for (int k = 0; k < n; ++k) {
    position += q * h * std::pow(k * h, 2) + w * h * std::pow(h * h * k * (k - 1) / 2.0, 2);
    velocity += q * h + w * h * std::pow(k * h, 2);
  }
  const double bias = b0 + n * w * h;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(P(a, a), position, 1e-9 * position);
    EXPECT_NEAR(P(a + 3, a + 3), velocity, 1e-9 * velocity);
    EXPECT_NEAR(P(a + 6, a + 6), bias, 1e-9 * bias);
  }
}

// Stabilizing solution of X = A^T X (I + G X)^-1 A + Q by the structured doubling algorithm
// (Chu, Fan, Lin 2005), converging quadratically; a different method from iterating the filter.
MatX solve_dare_by_doubling(MatX a, MatX g, MatX x) {
  const MatX identity = MatX::Identity(a.rows(), a.cols());
  for (int iteration = 0; iteration < 60; ++iteration) {
    const MatX w = (identity + g * x).inverse();
    const MatX a_next = a * w * a;
    const MatX g_next = g + a * w * g * a.transpose();
    const MatX x_next = x + a.transpose() * x * w * a;
    const double change = (x_next - x).norm() / x_next.norm();
    a = a_next;
    g = g_next;
    x = x_next;
    if (change < 1e-15) break;
  }
  return x;
}

TEST(NavigationFilter, GpsPeriodicSteadyStateSolvesTheRiccatiEquation) {
  const NavigationParams params;
  const NavigationFilter<6> filter(params);
  const double h = 0.1;
  Mat6 P = filter.initial_covariance(Vec3::Constant(2.0), Vec3::Constant(0.4));
  std::vector<ScalarMeasurement> scratch;
  SubStep s;
  s.h = h;
  Mat6 posterior_at_gps = Mat6::Zero();
  for (int edge = 0; edge < 300; ++edge) {
    for (int i = 1; i <= 10; ++i) {  // 10 sub-steps per edge: GPS at i = 5 and i = 10
      s.index = i;
      filter.step(NavigationMode::kGps, s, P, scratch);
      if (i == 5) posterior_at_gps = P;
    }
  }

  // One period from the prior at a GPS instant: update, then five predicts.
  MatX phi = MatX::Identity(6, 6);
  phi.block(0, 3, 3, 3) = h * MatX::Identity(3, 3);
  MatX q = MatX::Zero(6, 6);
  q.block(3, 3, 3, 3) = params.accel_std * params.accel_std * h * MatX::Identity(3, 3);
  MatX phi5 = MatX::Identity(6, 6), period_noise = MatX::Zero(6, 6);
  for (int k = 0; k < 5; ++k) {
    period_noise += phi5 * q * phi5.transpose();
    phi5 = phi * phi5;
  }
  MatX r_inverse = MatX::Zero(6, 6);
  for (int k = 0; k < 6; ++k) r_inverse(k, k) = 1.0 / std::pow(params.gps_std[std::size_t(k)], 2);
  // Prior recursion M' = Phi5 (M^-1 + R^-1)^-1 Phi5^T + Qp = A^T M (I + G M)^-1 A + Qp with
  // A = Phi5^T and G = R^-1.
  const MatX prior = solve_dare_by_doubling(phi5.transpose(), r_inverse, period_noise);
  const MatX identity = MatX::Identity(6, 6);
  const MatX posterior = prior * (identity + r_inverse * prior).inverse();
  // The reference itself solves the equation.
  const MatX residual = phi5 * posterior * phi5.transpose() + period_noise - prior;
  ASSERT_LT(residual.norm() / prior.norm(), 1e-12);

  EXPECT_LT(relative_error(posterior_at_gps, posterior), 1e-9) << "filter:\n"
                                                               << posterior_at_gps << "\nDARE:\n"
                                                               << posterior;
}

// The textbook batch update (I - K H) P, K = P H^T (H P H^T + R)^-1.
template <int N>
NavMatrix<N> standard_batch_update(const NavMatrix<N>& P,
                                   const std::vector<ScalarMeasurement>& measurements) {
  const int m = int(measurements.size());
  MatX H = MatX::Zero(m, N), R = MatX::Zero(m, m);
  for (int k = 0; k < m; ++k) {
    H.block(k, 0, 1, 6) = measurements[std::size_t(k)].h;
    R(k, k) = measurements[std::size_t(k)].variance;
  }
  const MatX p = P;
  const MatX K = p * H.transpose() * (H * p * H.transpose() + R).inverse();
  const MatX result = (MatX::Identity(N, N) - K * H) * p;
  return result;
}

std::vector<ScalarMeasurement> measurements_of(NavigationMode mode, const NavigationParams& params,
                                               const SubStep& s) {
  std::vector<ScalarMeasurement> out;
  make_measurement_model(mode, params)->append_measurements(s, out);
  return out;
}

SubStep typical_substep(const std::vector<Vec3>& landmarks) {
  SubStep s;
  s.index = 5;
  s.h = 0.1;
  s.position = Vec3(1.0, 2.0, 12.0);
  s.velocity = Vec3(2.5, -2.0, 1.0);
  s.height_above_terrain = 12.0;
  s.landmarks = landmarks;
  return s;
}

TEST(NavigationFilter, JosephUpdateAgreesWithTheStandardForm) {
  const NavigationParams params;
  const NavigationFilter<6> filter6(params);
  NavigationParams bias_params = params;
  bias_params.bias_state = true;
  const NavigationFilter<9> filter9(bias_params);
  const std::vector<Vec3> landmarks = {Vec3(4.0, -3.0, 0.0), Vec3(-2.0, 5.0, 1.0)};
  const SubStep s = typical_substep(landmarks);
  std::mt19937 rng(7);
  for (const NavigationMode mode :
       {NavigationMode::kGps, NavigationMode::kOpticalFlow, NavigationMode::kLandmark}) {
    const auto measurements = measurements_of(mode, params, s);
    ASSERT_FALSE(measurements.empty());
    for (int trial = 0; trial < 5; ++trial) {
      const Mat6 p6 = random_spd<6>(rng, 0.5);
      Mat6 joseph6 = p6;
      filter6.update(measurements, joseph6);
      EXPECT_LT(relative_error(joseph6, standard_batch_update<6>(p6, measurements)), 1e-10);
      const Mat9 p9 = random_spd<9>(rng, 0.5);
      Mat9 joseph9 = p9;
      filter9.update(measurements, joseph9);
      EXPECT_LT(relative_error(joseph9, standard_batch_update<9>(p9, measurements)), 1e-10);
    }
  }
}

template <int N>
void expect_symmetric_psd_over_long_flight(const NavigationParams& params) {
  const NavigationFilter<N> filter(params);
  const std::vector<Vec3> landmarks = {Vec3(3.0, 1.0, 0.0), Vec3(-4.0, -2.0, 0.0)};
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const auto mode = NavigationMode(m);
    NavMatrix<N> P = filter.initial_covariance(Vec3::Constant(2.0), Vec3::Constant(0.4));
    std::vector<ScalarMeasurement> scratch;
    SubStep s;
    s.landmarks = landmarks;
    for (int i = 1; i <= 10000; ++i) {
      const double t = 0.1 * i;
      s.index = (i - 1) % 12 + 1;  // 12-sub-step edges
      s.h = 0.1 - 0.01 * ((i / 12) % 3);
      s.position = Vec3(5.0 * std::sin(0.1 * t), 5.0 * std::cos(0.1 * t), 12.0 + std::sin(t));
      s.velocity = Vec3(0.5 * std::cos(0.1 * t), -0.5 * std::sin(0.1 * t), std::cos(t));
      s.height_above_terrain = s.position.z();
      filter.step(mode, s, P, scratch);
      if (i % 500 == 0) {
        ASSERT_TRUE(P == P.transpose()) << to_string(mode) << " at sub-step " << i;
        const Eigen::SelfAdjointEigenSolver<NavMatrix<N>> eigen(P);
        const double largest = eigen.eigenvalues().maxCoeff();
        ASSERT_GE(eigen.eigenvalues().minCoeff(), -1e-12 * largest)
            << to_string(mode) << " at sub-step " << i;
        ASSERT_TRUE(P.allFinite());
      }
    }
  }
}

TEST(NavigationFilter, StaysSymmetricPositiveSemidefiniteOverLongFlights) {
  NavigationParams params;
  expect_symmetric_psd_over_long_flight<6>(params);
  params.bias_state = true;
  params.initial_bias_std = 0.1;
  expect_symmetric_psd_over_long_flight<9>(params);
}

TEST(NavigationFilter, ScalarUpdateShrinksTheObservedVarianceByTheKalmanFactor) {
  const NavigationParams params;
  const NavigationFilter<6> filter(params);
  const std::vector<Vec3> landmarks = {Vec3(4.0, -3.0, 0.0)};
  const SubStep s = typical_substep(landmarks);
  std::mt19937 rng(3);
  for (const NavigationMode mode : {NavigationMode::kOpticalFlow, NavigationMode::kLandmark}) {
    for (const ScalarMeasurement& m : measurements_of(mode, params, s)) {
      const Mat6 before = random_spd<6>(rng, 0.3);
      Mat6 after = before;
      filter.update(std::span<const ScalarMeasurement>(&m, 1), after);
      const double a = m.h * before * m.h.transpose();
      const double expected = a * m.variance / (a + m.variance);
      EXPECT_NEAR(m.h * after * m.h.transpose(), expected, 1e-10 * expected);
    }
  }
}

TEST(NavigationFilter, OpticalFlowAndLandmarksReduceOnlyTheObservedDirections) {
  const NavigationParams params;
  const NavigationFilter<6> filter(params);
  const Mat6 before = filter.initial_covariance(Vec3::Constant(2.0), Vec3::Constant(0.4));

  // Optical flow sees velocity, and height through the nominal velocity; never X or Y.
  std::vector<Vec3> none;
  SubStep s = typical_substep(none);
  Mat6 flow = before;
  filter.update(measurements_of(NavigationMode::kOpticalFlow, params, s), flow);
  EXPECT_EQ(flow(0, 0), before(0, 0));
  EXPECT_EQ(flow(1, 1), before(1, 1));
  EXPECT_LT(flow(2, 2), 0.99 * before(2, 2));
  for (int a = 3; a < 6; ++a) EXPECT_LT(flow(a, a), 0.65 * before(a, a));

  // One landmark straight below sees X and Y only (its image does not move with height).
  const std::vector<Vec3> below = {Vec3(1.0, 2.0, 0.0)};
  s = typical_substep(below);
  Mat6 one = before;
  filter.update(measurements_of(NavigationMode::kLandmark, params, s), one);
  EXPECT_LT(one(0, 0), 0.1 * before(0, 0));
  EXPECT_LT(one(1, 1), 0.1 * before(1, 1));
  EXPECT_NEAR(one(2, 2), before(2, 2), 1e-12);
  EXPECT_TRUE((one.bottomRightCorner<3, 3>() == before.bottomRightCorner<3, 3>()));

  // Two landmarks off the nadir also see height.
  const std::vector<Vec3> two = {Vec3(6.0, 2.0, 0.0), Vec3(-4.0, 2.0, 0.0)};
  s = typical_substep(two);
  Mat6 both = before;
  filter.update(measurements_of(NavigationMode::kLandmark, params, s), both);
  EXPECT_LT(both(2, 2), 0.5 * before(2, 2));

  // In every case the update only removes information-free variance: before - after is PSD.
  for (const Mat6& after : {flow, one, both}) {
    const Eigen::SelfAdjointEigenSolver<Mat6> eigen(before - after);
    EXPECT_GE(eigen.eigenvalues().minCoeff(), -1e-12);
  }
}

// Image coordinates of a nadir camera at `position`, written from docs/model.md section 4.
Vec2 project(const Vec3& landmark, const Vec3& position) {
  const Vec3 r = landmark - position;
  const Vec3 c(r.x(), -r.y(), -r.z());
  return Vec2(c.x() / c.z(), c.y() / c.z());
}

TEST(MeasurementModels, LandmarkRowsAreTheJacobianOfTheProjection) {
  const NavigationParams params;
  const std::vector<Vec3> landmarks = {Vec3(4.0, -3.0, 0.0), Vec3(-2.0, 5.0, 1.5),
                                       Vec3(1.0, 2.0, 3.0)};
  const SubStep s = typical_substep(landmarks);
  const auto rows = measurements_of(NavigationMode::kLandmark, params, s);
  ASSERT_EQ(rows.size(), 2 * landmarks.size());
  const double step = 1e-5;
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3 dx = step * Vec3::Unit(axis);
      const Vec2 derivative =
          (project(landmarks[l], s.position + dx) - project(landmarks[l], s.position - dx)) /
          (2 * step);
      EXPECT_NEAR(rows[2 * l].h(axis), derivative.x(), 1e-8);
      EXPECT_NEAR(rows[2 * l + 1].h(axis), derivative.y(), 1e-8);
    }
    for (int axis = 3; axis < 6; ++axis) {
      EXPECT_EQ(rows[2 * l].h(axis), 0.0);
      EXPECT_EQ(rows[2 * l + 1].h(axis), 0.0);
    }
    EXPECT_DOUBLE_EQ(rows[2 * l].variance, 0.03 * 0.03);
  }
}

TEST(MeasurementModels, OpticalFlowRowsAreTheJacobianOfVelocityOverHeight) {
  const NavigationParams params;
  std::vector<Vec3> none;
  const SubStep s = typical_substep(none);
  const double terrain = s.position.z() - s.height_above_terrain;
  const auto flow = [&](const Vec6& x) -> Vec3 { return x.tail<3>() / (x(2) - terrain); };
  Vec6 nominal;
  nominal << s.position, s.velocity;
  const auto rows = measurements_of(NavigationMode::kOpticalFlow, params, s);
  ASSERT_EQ(rows.size(), 3u);
  const double step = 1e-6;
  for (int axis = 0; axis < 6; ++axis) {
    const Vec6 dx = step * Vec6::Unit(axis);
    const Vec3 derivative = (flow(nominal + dx) - flow(nominal - dx)) / (2 * step);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rows[std::size_t(k)].h(axis), derivative(k), 1e-8);
  }
  EXPECT_DOUBLE_EQ(rows[0].variance, 0.02 * 0.02);
  EXPECT_DOUBLE_EQ(rows[1].variance, 0.02 * 0.02);
  EXPECT_DOUBLE_EQ(rows[2].variance, 0.04 * 0.04);
}

TEST(MeasurementModels, GpsMeasuresPositionAndVelocityEveryFifthSubstep) {
  const NavigationParams params;
  const auto gps = make_measurement_model(NavigationMode::kGps, params);
  const auto ins = make_measurement_model(NavigationMode::kIns, params);
  std::vector<Vec3> none;
  SubStep s = typical_substep(none);
  for (int i = 1; i <= 15; ++i) {
    s.index = i;
    std::vector<ScalarMeasurement> out;
    gps->append_measurements(s, out);
    ins->append_measurements(s, out);
    if (i % 5 != 0) {
      EXPECT_TRUE(out.empty()) << i;
      continue;
    }
    ASSERT_EQ(out.size(), 6u) << i;
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(out[std::size_t(k)].h, RowVec6::Unit(k));
      EXPECT_DOUBLE_EQ(out[std::size_t(k)].variance, std::pow(params.gps_std[std::size_t(k)], 2));
    }
  }
}

TEST(MeasurementModels, DegenerateGeometrySkipsTheMeasurement) {
  const NavigationParams params;
  std::vector<Vec3> none;
  SubStep s = typical_substep(none);
  for (const double height : {0.0, -3.0, std::numeric_limits<double>::infinity()}) {
    s.height_above_terrain = height;
    EXPECT_TRUE(measurements_of(NavigationMode::kOpticalFlow, params, s).empty()) << height;
  }
  // A landmark level with or above the camera has no image; the others still count.
  const std::vector<Vec3> landmarks = {Vec3(3.0, 2.0, 12.0), Vec3(3.0, 2.0, 20.0),
                                       Vec3(3.0, 2.0, 0.0)};
  s = typical_substep(landmarks);
  const auto rows = measurements_of(NavigationMode::kLandmark, params, s);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].h(0), -1.0 / 12.0, 1e-15);
}

TEST(NavigationFilter, TransferIsTheProductOfTheStepFactors) {
  NavigationParams params;
  params.bias_state = true;
  const NavigationFilter<9> filter(params);
  std::mt19937 rng(11);
  const std::vector<Vec3> landmarks = {Vec3(4.0, -3.0, 0.0), Vec3(-2.0, 5.0, 1.0)};
  for (const NavigationMode mode : {NavigationMode::kIns, NavigationMode::kGps,
                                    NavigationMode::kOpticalFlow, NavigationMode::kLandmark}) {
    const SubStep s = typical_substep(landmarks);
    const Mat9 before = random_spd<9>(rng, 0.4);
    Eigen::Matrix<double, 6, 9> cross;
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 9; ++c) cross(r, c) = normal(rng);
    }
    const Eigen::Matrix<double, 6, 9> cross_before = cross;

    Mat9 P = before;
    std::vector<ScalarMeasurement> scratch;
    FilterTransfer<9> transfer;
    transfer.cross = &cross;
    filter.step(mode, s, P, scratch, &transfer);

    // Reference: Phi, then the textbook gain of each scalar measurement in turn.
    Mat9 phi = Mat9::Identity();
    phi.block<3, 3>(0, 3) = s.h * Mat3::Identity();
    phi.block<3, 3>(3, 6) = -s.h * Mat3::Identity();
    Mat9 q = Mat9::Zero();
    q.block<3, 3>(3, 3) = std::pow(params.accel_std, 2) * s.h * Mat3::Identity();
    q.block<3, 3>(6, 6) = std::pow(params.bias_walk_std, 2) * s.h * Mat3::Identity();
    Mat9 reference_p = phi * before * phi.transpose() + q;
    Mat9 reference_transition = phi;
    for (const ScalarMeasurement& m : measurements_of(mode, params, s)) {
      Eigen::Matrix<double, 1, 9> h = Eigen::Matrix<double, 1, 9>::Zero();
      h.head<6>() = m.h;
      const Eigen::Matrix<double, 9, 1> k =
          reference_p * h.transpose() / (h * reference_p * h.transpose() + m.variance);
      const Mat9 factor = Mat9::Identity() - k * h;
      reference_p = factor * reference_p;
      reference_transition = factor * reference_transition;
    }
    EXPECT_LT(relative_error(P, reference_p), 1e-10) << to_string(mode);
    EXPECT_LT(relative_error(transfer.transition, reference_transition), 1e-10) << to_string(mode);
    const MatX expected_cross = cross_before * reference_transition.transpose();
    EXPECT_LT(relative_error(cross, expected_cross), 1e-10) << to_string(mode);
  }
}

TEST(NavigationFilter, InitialCovarianceIsDiagonal) {
  NavigationParams params;
  params.bias_state = true;
  params.initial_bias_std = 0.2;
  const NavigationFilter<9> filter(params);
  const Mat9 P = filter.initial_covariance(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3));
  Eigen::Matrix<double, 9, 1> expected;
  expected << 1, 4, 9, 0.01, 0.04, 0.09, 0.04, 0.04, 0.04;
  EXPECT_TRUE(P.diagonal().isApprox(expected));
  EXPECT_EQ((P - Mat9(P.diagonal().asDiagonal())).norm(), 0.0);
}

}  // namespace
}  // namespace corridor
