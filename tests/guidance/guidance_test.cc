#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <ostream>
#include <random>
#include <type_traits>
#include <vector>

#include "corridor/core/wall.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/guidance/guidance_model.h"
#include "corridor/map/lattice.h"

// References here are written from docs/model.md sections 3 and 5 without the code under test: the
// paper's wall-frame equations with their own rotation, the 12 x 12 joint covariance propagated as
// one dense matrix, and a seeded Monte Carlo of the closed loop (true double integrator, guidance
// law on a simulated Kalman filter estimate or on simulated wall sensors).

namespace corridor {
namespace {

using MatX = Eigen::MatrixXd;

OccupancyMap flat_map() {
  OccupancyMap map(LatticeGeometry{Vec3(-100, -50, 0), Vec3(2, 2, 3), NodeIndex{101, 101, 14}});
  apply_flat_terrain(map, 0.0);
  return map;
}

// A ~12 s flight over 10 edges with turns, climbs and descents, staying 12-15 m above flat ground;
// every edge is within 30 deg of parallel to the wall y = 12 (normal -y) of `wall_for`.
std::vector<Vec3> test_path() {
  return {Vec3(0, 0, 12),  Vec3(4, 0, 12),  Vec3(8, 2, 12),   Vec3(10, 2, 15),
          Vec3(14, 2, 15), Vec3(16, 4, 12), Vec3(20, 4, 12),  Vec3(24, 6, 15),
          Vec3(28, 6, 15), Vec3(32, 6, 12), Vec3(35.5, 6, 12)};
}

Wall wall_for(const Vec3& end_node) {
  Wall wall;
  wall.normal = Vec3(0, -1, 0);
  wall.distance = 12.0 - end_node.y();
  wall.face_centre = Vec3(end_node.x(), 12.0, end_node.z());
  return wall;
}

std::vector<EdgeSpec> edges_of(const std::vector<Vec3>& path, NavigationMode navigation,
                               GuidanceMode guidance) {
  std::vector<EdgeSpec> edges;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    EdgeSpec edge;
    edge.from = path[k];
    edge.to = path[k + 1];
    edge.navigation = navigation;
    edge.guidance = guidance;
    if (guidance == GuidanceMode::kWallFollowing)
      edge.reference = to_reference(wall_for(path[k + 1]));
    edges.push_back(edge);
  }
  return edges;
}

template <int N>
Belief<N> fly(const EdgePropagator<N>& propagator, const std::vector<EdgeSpec>& edges,
              const Belief<N>& start, std::type_identity_t<std::vector<Belief<N>>*> trace = nullptr,
              std::type_identity_t<GuidanceRunCache<N>*> wall_runs = nullptr) {
  const OccupancyMap map = flat_map();
  Belief<N> belief = start;
  std::vector<ScalarMeasurement> scratch;
  for (const EdgeSpec& edge : edges) {
    propagator.propagate(edge, map, belief, scratch, trace, wall_runs);
  }
  return belief;
}

Mat3 diag3(double a, double b, double c) { return Vec3(a, b, c).asDiagonal(); }
Mat3 block3(const Mat6& m, int row, int col) { return m.block<3, 3>(row, col); }
Eigen::Matrix<double, 3, 6> top_rows(const Mat6& m) { return m.topRows<3>(); }

TEST(SubstepCount, IsTheCeilingAndNeverBelowOne) {
  EXPECT_EQ(substep_count(0.5, 0.1), 5);
  EXPECT_EQ(substep_count(0.3, 0.1), 3);
  EXPECT_EQ(substep_count(0.7, 0.1), 7);
  EXPECT_EQ(substep_count(1.2, 0.1), 12);
  EXPECT_EQ(substep_count(2.0 / 3.5, 0.1), 6);
  EXPECT_EQ(substep_count(std::sqrt(17.0) / 3.5, 0.1), 12);
  EXPECT_EQ(substep_count(0.5000001, 0.1), 6);
  EXPECT_EQ(substep_count(0.01, 0.1), 1);
  EXPECT_EQ(substep_count(0.0, 0.1), 1);
}

TEST(ExecutionModel, NamesAndDefaults) {
  EXPECT_EQ(to_string(ExecutionModelKind::kPaper), "paper");
  EXPECT_EQ(to_string(ExecutionModelKind::kJoint), "joint");
  EXPECT_EQ(parse_execution_model("paper"), ExecutionModelKind::kPaper);
  EXPECT_EQ(parse_execution_model("joint"), ExecutionModelKind::kJoint);
  EXPECT_FALSE(parse_execution_model("Joint").has_value());
  GuidanceParams params;
  EXPECT_DOUBLE_EQ(params.derivative_gain(), 1.4 * std::sqrt(0.1));
  params.kd = 0.7;
  EXPECT_DOUBLE_EQ(params.derivative_gain(), 0.7);
  EXPECT_EQ(GuidanceParams{}.execution_model, ExecutionModelKind::kJoint);
}

TEST(EdgePropagator, TracesOneBeliefPerSubstepAndSkipsZeroLengthEdges) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{},
                                     ExecutionModelKind::kJoint);
  const OccupancyMap map = flat_map();
  std::vector<ScalarMeasurement> scratch;
  Belief<6> belief = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  EXPECT_TRUE(belief.E == belief.P);
  EXPECT_TRUE(belief.C == -belief.P);
  std::vector<Belief<6>> trace;
  EdgeSpec edge;
  edge.from = Vec3(0, 0, 12);
  edge.to = Vec3(2, 2, 15);  // sqrt(17) m: 1.178 s, 12 sub-steps
  propagator.propagate(edge, map, belief, scratch, &trace);
  ASSERT_EQ(trace.size(), 12u);
  EXPECT_TRUE(trace.back().E == belief.E);

  const Belief<6> before = belief;
  edge.from = edge.to;
  propagator.propagate(edge, map, belief, scratch, &trace);
  EXPECT_EQ(trace.size(), 12u);
  EXPECT_TRUE(belief.E == before.E && belief.P == before.P && belief.C == before.C);

  const EdgePropagator<6> paper(NavigationParams{}, GuidanceParams{}, ExecutionModelKind::kPaper);
  EXPECT_TRUE(paper.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4)).C.isZero());
}

TEST(GuidanceModel, ClosedLoopMatricesHaveTheKinematicStructure) {
  const GuidanceParams params;
  const NavigationParams nav;
  const double kp = 0.1, kd = 1.4 * std::sqrt(0.1), h = 0.0925;
  const Wall wall{Vec3(std::sin(0.3), -std::cos(0.3), 0.0), 6.0, Vec3::Zero()};
  const GuidanceReference reference = to_reference(wall);
  for (int g = 0; g < kGuidanceModeCount; ++g) {
    const auto model = make_guidance_model(GuidanceMode(g), params, nav.optical_flow_std);
    const ClosedLoopStep step = model->closed_loop({h, Vec3(3.0, 1.0, -1.5), &reference});
    // Kinematics X' = X + h V whatever the law; the law only sets the acceleration.
    EXPECT_TRUE(block3(step.transition, 0, 0).isIdentity(0.0));
    EXPECT_TRUE(block3(step.transition, 0, 3).isApprox(h * Mat3::Identity()));
    EXPECT_TRUE(top_rows(step.coupling).isZero(0.0));
    EXPECT_TRUE(step.coupling.isApprox(-h * step.feedback) || step.feedback.isZero(0.0));
    EXPECT_TRUE(block3(step.transition, 3, 3).isApprox((1.0 - h * kd) * Mat3::Identity()));
    EXPECT_TRUE(step.paper_noise.isApprox(step.paper_noise.transpose()));
    if (GuidanceMode(g) == GuidanceMode::kWaypoint) {
      EXPECT_TRUE(step.reads_estimate);
      EXPECT_TRUE(block3(step.transition, 3, 0).isApprox(-h * kp * Mat3::Identity()));
      EXPECT_TRUE(block3(step.feedback, 3, 0).isApprox(kp * Mat3::Identity()));
      EXPECT_TRUE(block3(step.feedback, 3, 3).isApprox(kd * Mat3::Identity()));
      EXPECT_TRUE(step.paper_noise.isZero(0.0));  // Qg = 0 in the benchmark
    } else {
      EXPECT_FALSE(step.reads_estimate);
      EXPECT_TRUE(step.coupling.isZero(0.0));
      // Position feedback only along the normal: -h kp n n^T.
      const Mat3 expected = -h * kp * wall.normal * wall.normal.transpose();
      EXPECT_TRUE(block3(step.transition, 3, 0).isApprox(expected));
      EXPECT_TRUE(step.joint_noise.isApprox(h * step.paper_noise));
    }
  }
  const Mat3 l = world_to_wall(wall.normal);
  EXPECT_TRUE((l * l.transpose()).isIdentity(1e-15));
  EXPECT_NEAR(l.determinant(), 1.0, 1e-15);
  EXPECT_TRUE((l * -wall.normal).isApprox(Vec3::UnitY()));
  EXPECT_TRUE((l * Vec3::UnitZ()).isApprox(Vec3::UnitZ()));
}

// L3(psi): world to wall frame, the paper's z rotation; psi is the direction of the wall's x axis.
Mat3 l3(double psi) {
  Mat3 l;
  l << std::cos(psi), std::sin(psi), 0, -std::sin(psi), std::cos(psi), 0, 0, 0, 1;
  return l;
}

TEST(PaperModel, WallFollowingIsThePaperEquationInTheWallFrame) {
  GuidanceParams params;
  params.execution_model = ExecutionModelKind::kPaper;
  const NavigationParams nav;
  const EdgePropagator<6> propagator(nav, params, ExecutionModelKind::kPaper);
  // A slanted wall (normal 30 deg off -y) to exercise the rotation.
  const double angle = 0.5235987755982988;
  EdgeSpec edge;
  edge.from = Vec3(0, 0, 12);
  edge.to = Vec3(4.0 * std::cos(angle), 4.0 * std::sin(angle), 13.5);
  edge.guidance = GuidanceMode::kWallFollowing;
  edge.navigation = NavigationMode::kGps;
  const Wall wall{Vec3(std::sin(angle), -std::cos(angle), 0.0), 7.5, Vec3::Zero()};
  edge.reference = to_reference(wall);
  Belief<6> start = propagator.initial_belief(Vec3(2.0, 1.0, 1.5), Vec3(0.4, 0.3, 0.2));
  start.E(0, 1) = start.E(1, 0) = 0.5;
  start.E(1, 3) = start.E(3, 1) = -0.2;
  const Belief<6> end = fly(propagator, {edge}, start);

  // Reference: the wall's x axis points along psi where n = (sin psi, -cos psi, 0).
  const double psi = std::atan2(wall.normal.x(), -wall.normal.y());
  const Mat3 l = l3(psi);
  Mat6 t = Mat6::Zero();
  t.topLeftCorner<3, 3>() = l;
  t.bottomRightCorner<3, 3>() = l;
  const double kp = 0.1, kd = 1.4 * std::sqrt(0.1), d = 7.5;
  Mat6 a = Mat6::Zero();
  a.topRightCorner<3, 3>() = Mat3::Identity();
  a.bottomLeftCorner<3, 3>() = -diag3(0, kp, 0);
  a.bottomRightCorner<3, 3>() = -kd * Mat3::Identity();
  const double length = (edge.to - edge.from).norm();
  const double duration = length / 3.5;
  const int n = int(std::ceil(duration / 0.1));
  const double h = duration / n;
  const Vec3 v_wall = l * (3.5 / length) * (edge.to - edge.from);
  Eigen::Matrix4d hm = Eigen::Matrix4d::Zero();
  hm(0, 0) = -1;
  hm.block<3, 1>(1, 0) = v_wall / d;
  hm.block<3, 3>(1, 1) = d * Mat3::Identity();
  const Eigen::Vector4d sensors(0.1 * 0.1, 0.02 * 0.02, 0.04 * 0.04, 0.02 * 0.02);
  const Eigen::Matrix4d r = hm * sensors.asDiagonal() * hm.transpose();
  Eigen::Matrix<double, 6, 4> b = Eigen::Matrix<double, 6, 4>::Zero();
  b(4, 0) = kp;
  b.block<3, 3>(3, 1) = kd * Mat3::Identity();
  Mat6 e_wall = t * start.E * t.transpose();
  for (int i = 0; i < n; ++i) {
    e_wall += (a * e_wall + e_wall * a.transpose() + b * r * b.transpose()) * h;
  }
  const Mat6 expected = t.transpose() * e_wall * t;
  EXPECT_LT((end.E - expected).norm() / expected.norm(), 1e-12) << end.E << "\n\n" << expected;
}

TEST(PaperModel, WaypointIsTheEulerStepOfEquation12) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{},
                                     ExecutionModelKind::kPaper);
  const auto edges = edges_of(test_path(), NavigationMode::kGps, GuidanceMode::kWaypoint);
  const Belief<6> start = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  std::vector<Belief<6>> trace;
  const Belief<6> end = fly(propagator, edges, start, &trace);

  const double kp = 0.1, kd = 1.4 * std::sqrt(0.1);
  Mat6 a = Mat6::Zero();
  a.topRightCorner<3, 3>() = Mat3::Identity();
  a.bottomLeftCorner<3, 3>() = -kp * Mat3::Identity();
  a.bottomRightCorner<3, 3>() = -kd * Mat3::Identity();
  Mat6 b = Mat6::Zero();
  b.bottomLeftCorner<3, 3>() = kp * Mat3::Identity();
  b.bottomRightCorner<3, 3>() = kd * Mat3::Identity();
  Mat6 e = start.E;
  Mat6 p = start.P;  // P at the start of each sub-step
  std::size_t index = 0;
  for (const EdgeSpec& edge : edges) {
    const double duration = (edge.to - edge.from).norm() / 3.5;
    const int n = int(std::ceil(duration / 0.1 - 1e-9));
    const double h = duration / n;
    for (int i = 0; i < n; ++i) {
      e += (a * e + e * a.transpose() + b * p * b.transpose()) * h;
      p = trace[index++].P;
    }
  }
  ASSERT_EQ(index, trace.size());
  EXPECT_LT((end.E - e).norm() / e.norm(), 1e-12);
}

TEST(PaperModel, WallFollowingNeverReadsTheLocalizationCovariance) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{},
                                     ExecutionModelKind::kPaper);
  const auto edges = edges_of(test_path(), NavigationMode::kIns, GuidanceMode::kWallFollowing);
  const Belief<6> start = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  Belief<6> other = start;
  other.P *= 25.0;
  const Belief<6> a = fly(propagator, edges, start);
  const Belief<6> b = fly(propagator, edges, other);
  EXPECT_TRUE(a.E == b.E);
  EXPECT_FALSE(a.P == b.P);
}

TEST(JointModel, WallFollowingDoesNotDependOnTheNavigationMode) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{},
                                     ExecutionModelKind::kJoint);
  const Belief<6> start = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  const std::vector<Vec3> landmarks = {Vec3(20, 3, 0)};
  const auto ins = edges_of(test_path(), NavigationMode::kIns, GuidanceMode::kWallFollowing);
  const Mat6 reference = fly(propagator, ins, start).E;
  for (const NavigationMode mode :
       {NavigationMode::kGps, NavigationMode::kOpticalFlow, NavigationMode::kLandmark}) {
    auto edges = edges_of(test_path(), mode, GuidanceMode::kWallFollowing);
    for (EdgeSpec& edge : edges) edge.landmarks = landmarks;
    const Belief<6> end = fly(propagator, edges, start);
    EXPECT_TRUE(end.E == reference) << to_string(mode);
  }
  // ... while waypoint tracking does.
  const auto gps = edges_of(test_path(), NavigationMode::kGps, GuidanceMode::kWaypoint);
  const auto dead = edges_of(test_path(), NavigationMode::kIns, GuidanceMode::kWaypoint);
  EXPECT_LT(fly(propagator, gps, start).E(0, 0), 0.5 * fly(propagator, dead, start).E(0, 0));
}

// The joint model as one dense (6 + N) x (6 + N) covariance of [e; x~]: z <- A z + noise with
// A = [I + h A~, -h B~; 0, Phi], then z <- [I, 0; 0, I - K H] z - [0; K] nu, K the batch gain.
template <int N>
void expect_joint_equals_dense_propagation(const NavigationParams& nav, NavigationMode mode,
                                           GuidanceMode guidance) {
  const GuidanceParams params;
  const EdgePropagator<N> propagator(nav, params, ExecutionModelKind::kJoint);
  auto edges = edges_of(test_path(), mode, guidance);
  const std::vector<Vec3> landmarks = {Vec3(12, 3, 0), Vec3(20, 8, 2)};
  for (EdgeSpec& edge : edges) edge.landmarks = landmarks;
  Belief<N> start = propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4));
  const Belief<N> end = fly(propagator, edges, start);

  constexpr int M = 6 + N;
  using MatM = Eigen::Matrix<double, M, M>;
  MatM sigma = MatM::Zero();
  sigma.template topLeftCorner<6, 6>() = start.E;
  sigma.template topRightCorner<6, N>() = start.C;
  sigma.template bottomLeftCorner<N, 6>() = start.C.transpose();
  sigma.template bottomRightCorner<N, N>() = start.P;
  const double kp = params.kp, kd = params.derivative_gain();
  const auto model = make_measurement_model(mode, nav);
  for (const EdgeSpec& edge : edges) {
    const Vec3 delta = edge.to - edge.from;
    const double duration = delta.norm() / edge.speed;
    const int n = int(std::ceil(duration / 0.1 - 1e-9));
    const double h = duration / n;
    const Vec3 velocity = edge.speed * delta.normalized();
    Mat3 kp_world = kp * Mat3::Identity();
    Mat6 noise = Mat6::Zero();
    bool reads = true;
    if (guidance == GuidanceMode::kWallFollowing) {
      // Wall y axis = -n; in the world frame Kp = kp n n^T and B~ R B~^T from the wall frame.
      const Wall wall = wall_of(*edge.reference);
      const Vec3 nrm = wall.normal;
      const Vec3 x_axis(-nrm.y(), nrm.x(), 0.0);
      Mat3 l;
      l.row(0) = x_axis;
      l.row(1) = -nrm;
      l.row(2) = Vec3::UnitZ();
      kp_world = kp * nrm * nrm.transpose();
      const double d = wall.distance;
      Eigen::Matrix4d hm = Eigen::Matrix4d::Zero();
      hm(0, 0) = -1;
      hm.block<3, 1>(1, 0) = l * velocity / d;
      hm.block<3, 3>(1, 1) = d * Mat3::Identity();
      const Eigen::Matrix4d r =
          hm * Eigen::Vector4d(0.01, 0.0004, 0.0016, 0.0004).asDiagonal() * hm.transpose();
      Eigen::Matrix<double, 6, 4> b = Eigen::Matrix<double, 6, 4>::Zero();
      b(4, 0) = kp;
      b.block<3, 3>(3, 1) = kd * Mat3::Identity();
      Mat6 t = Mat6::Zero();
      t.topLeftCorner<3, 3>() = l;
      t.bottomRightCorner<3, 3>() = l;
      noise = h * h * t.transpose() * b * r * b.transpose() * t;
      reads = false;
    }
    MatM a = MatM::Identity();
    a.template block<3, 3>(0, 3) = h * Mat3::Identity();
    a.template block<3, 3>(3, 0) = -h * kp_world;
    a.template block<3, 3>(3, 3) = (1 - h * kd) * Mat3::Identity();
    if (reads) {
      a.template block<3, 3>(3, 6) = -h * kp * Mat3::Identity();
      a.template block<3, 3>(3, 9) = -h * kd * Mat3::Identity();
    }
    a.template block<3, 3>(6, 9) = h * Mat3::Identity();
    if constexpr (N == 9) a.template block<3, 3>(9, 12) = -h * Mat3::Identity();
    MatM q = MatM::Zero();
    q.template topLeftCorner<6, 6>() = noise;
    q.template block<3, 3>(9, 9) = nav.accel_std * nav.accel_std * h * Mat3::Identity();
    if constexpr (N == 9) {
      q.template block<3, 3>(12, 12) = nav.bias_walk_std * nav.bias_walk_std * h * Mat3::Identity();
    }
    for (int i = 1; i <= n; ++i) {
      sigma = a * sigma * a.transpose() + q;
      SubStep s;
      s.index = i;
      s.h = h;
      s.position = edge.from + (double(i) / n) * delta;
      s.velocity = velocity;
      s.height_above_terrain = s.position.z();
      s.landmarks = edge.landmarks;
      std::vector<ScalarMeasurement> rows;
      model->append_measurements(s, rows);
      if (rows.empty()) continue;
      const int m = int(rows.size());
      MatX hx = MatX::Zero(m, N), r = MatX::Zero(m, m);
      for (int k = 0; k < m; ++k) {
        hx.block(k, 0, 1, 6) = rows[std::size_t(k)].h;
        r(k, k) = rows[std::size_t(k)].variance;
      }
      const MatX p = sigma.template bottomRightCorner<N, N>();
      const MatX gain = p * hx.transpose() * (hx * p * hx.transpose() + r).inverse();
      MatX update = MatX::Identity(M, M);
      update.bottomRightCorner(N, N) -= gain * hx;
      MatX noise_in = MatX::Zero(M, m);
      noise_in.bottomRows(N) = -gain;
      sigma = update * sigma * update.transpose() + noise_in * r * noise_in.transpose();
    }
  }
  const MatX e = sigma.template topLeftCorner<6, 6>();
  const MatX c = sigma.template topRightCorner<6, N>();
  const MatX p = sigma.template bottomRightCorner<N, N>();
  const std::string what = std::string(to_string(mode)) + "/" + std::string(to_string(guidance));
  EXPECT_LT((MatX(end.E) - e).norm() / e.norm(), 1e-9) << what;
  EXPECT_LT((MatX(end.C) - c).norm() / c.norm(), 1e-9) << what;
  EXPECT_LT((MatX(end.P) - p).norm() / p.norm(), 1e-9) << what;
}

TEST(JointModel, EqualsTheDenseJointCovariancePropagation) {
  NavigationParams nav;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    for (int g = 0; g < kGuidanceModeCount; ++g) {
      expect_joint_equals_dense_propagation<6>(nav, NavigationMode(m), GuidanceMode(g));
    }
  }
  nav.bias_state = true;
  nav.initial_bias_std = 0.1;
  expect_joint_equals_dense_propagation<9>(nav, NavigationMode::kGps, GuidanceMode::kWaypoint);
  expect_joint_equals_dense_propagation<9>(nav, NavigationMode::kOpticalFlow,
                                           GuidanceMode::kWallFollowing);
}

// Edge durations at the default speed, as the planner's evaluator precomputes runs for them.
std::vector<double> edge_durations(const std::vector<Vec3>& path) {
  std::vector<double> durations;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    durations.push_back((path[k + 1] - path[k]).norm() / EdgeSpec{}.speed);
  }
  return durations;
}

// The test path's edges with two landmarks in view of each (used by the landmark mode only).
std::vector<EdgeSpec> edges_seeing_landmarks(const std::vector<Vec3>& path,
                                             NavigationMode navigation, GuidanceMode guidance) {
  static const std::vector<Vec3> landmarks = {Vec3(10, 3, 0), Vec3(25, 8, 0)};
  std::vector<EdgeSpec> edges = edges_of(path, navigation, guidance);
  for (EdgeSpec& edge : edges) edge.landmarks = landmarks;
  return edges;
}

// The precomputed run transfers (the planner's fast path) against the sub-step loop, for every
// navigation mode: INS-only edges are one transfer, GPS edges one per GPS period, optical flow
// and landmark edges fall back to single sub-steps.
template <int N>
void expect_runs_equal_the_substep_loop(const NavigationParams& nav) {
  const EdgePropagator<N> loop(nav, GuidanceParams{}, ExecutionModelKind::kJoint);
  EdgePropagator<N> fast(nav, GuidanceParams{}, ExecutionModelKind::kJoint);
  const std::vector<Vec3> path = test_path();
  const std::vector<double> durations = edge_durations(path);
  fast.precompute_runs(durations);
  for (const double d : durations) ASSERT_TRUE(fast.has_runs_for(d));
  EXPECT_FALSE(fast.has_runs_for(durations.front() * 1.5));
  const Belief<N> start = loop.initial_belief(Vec3(2, 2, 2), Vec3(0.4, 0.4, 0.4));
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const std::vector<EdgeSpec> edges =
        edges_seeing_landmarks(path, NavigationMode(m), GuidanceMode::kWaypoint);
    const Belief<N> a = fly(loop, edges, start);
    const Belief<N> b = fly(fast, edges, start);
    const std::string what = std::string(to_string(NavigationMode(m))) + " N=" + std::to_string(N);
    EXPECT_LT((a.E - b.E).norm(), 1e-12 * a.E.norm()) << what;
    EXPECT_LT((a.C - b.C).norm(), 1e-12 * a.C.norm()) << what;
    EXPECT_LT((a.P - b.P).norm(), 1e-12 * a.P.norm()) << what;
    EXPECT_EQ(b.E, b.E.transpose()) << what;
    EXPECT_EQ(b.P, b.P.transpose()) << what;
  }
  // A traced flight never takes the fast path: it needs every sub-step.
  std::vector<Belief<N>> trace;
  fly(fast, edges_of(path, NavigationMode::kIns, GuidanceMode::kWaypoint), start, &trace);
  EXPECT_GT(trace.size(), path.size());
}

// Wall following's runs (E alone, C from the left, the filter's P): equal to the loop for every
// navigation mode; the same numbers from a cached table, a fresh one and one built past the
// cache's capacity; the loop without a cache or with a trace.
template <int N>
void expect_wall_runs_equal_the_substep_loop(const NavigationParams& nav) {
  const EdgePropagator<N> loop(nav, GuidanceParams{}, ExecutionModelKind::kJoint);
  EdgePropagator<N> fast(nav, GuidanceParams{}, ExecutionModelKind::kJoint);
  const std::vector<Vec3> path = test_path();
  const std::vector<double> durations = edge_durations(path);
  fast.precompute_runs(durations);
  const Belief<N> start = loop.initial_belief(Vec3(2, 2, 2), Vec3(0.4, 0.4, 0.4));
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const std::vector<EdgeSpec> edges =
        edges_seeing_landmarks(path, NavigationMode(m), GuidanceMode::kWallFollowing);
    const std::string what = std::string(to_string(NavigationMode(m))) + " N=" + std::to_string(N);

    const Belief<N> a = fly(loop, edges, start);
    GuidanceRunCache<N> cache;
    const Belief<N> b = fly(fast, edges, start, nullptr, &cache);
    EXPECT_EQ(cache.size(), edges.size()) << what;  // every edge has its own wall offset
    EXPECT_GT(cache.bytes(), edges.size() * sizeof(Mat6)) << what;
    EXPECT_LT((a.E - b.E).norm(), 1e-12 * a.E.norm()) << what;
    EXPECT_LT((a.C - b.C).norm(), 1e-12 * a.C.norm()) << what;
    EXPECT_LT((a.P - b.P).norm(), 1e-12 * a.P.norm()) << what;
    EXPECT_EQ(b.E, b.E.transpose()) << what;
    EXPECT_EQ(b.P, b.P.transpose()) << what;

    // From the cache now: the same bits.
    const Belief<N> again = fly(fast, edges, start, nullptr, &cache);
    EXPECT_EQ(cache.size(), edges.size()) << what;
    EXPECT_EQ(again.E, b.E) << what;
    EXPECT_EQ(again.C, b.C) << what;
    EXPECT_EQ(again.P, b.P) << what;
    // A full cache builds each table for its edge: the same bits again.
    GuidanceRunCache<N> full(2);
    const Belief<N> past_capacity = fly(fast, edges, start, nullptr, &full);
    EXPECT_EQ(full.size(), 2u) << what;
    EXPECT_EQ(past_capacity.E, b.E) << what;
    EXPECT_EQ(past_capacity.C, b.C) << what;
    // Without a cache the propagator flies the loop.
    const Belief<N> uncached = fly(fast, edges, start);
    EXPECT_EQ(uncached.E, a.E) << what;
    EXPECT_EQ(uncached.C, a.C) << what;
  }
  // A traced flight never takes the fast path.
  GuidanceRunCache<N> cache;
  std::vector<Belief<N>> trace;
  fly(fast, edges_of(path, NavigationMode::kIns, GuidanceMode::kWallFollowing), start, &trace,
      &cache);
  EXPECT_GT(trace.size(), path.size());
  EXPECT_EQ(cache.size(), 0u);
}

// Waypoint and wall-following runs, with the default GPS period, a shorter one, and the bias
// state.
TEST(JointModel, PrecomputedRunsEqualTheSubStepLoop) {
  NavigationParams nav;
  expect_runs_equal_the_substep_loop<6>(nav);
  expect_wall_runs_equal_the_substep_loop<6>(nav);
  nav.gps_period_substeps = 3;
  expect_runs_equal_the_substep_loop<6>(nav);
  expect_wall_runs_equal_the_substep_loop<6>(nav);
  nav.bias_state = true;
  nav.initial_bias_std = 0.1;
  expect_runs_equal_the_substep_loop<9>(nav);
  expect_wall_runs_equal_the_substep_loop<9>(nav);
}

// The belief at the end of `edge` from `start` (waypoint tracking): the next edge's start.
template <int N>
Belief<N> computed_start_for_next(const Belief<N>& start, const EdgePropagator<N>& propagator,
                                  const EdgeSpec& edge, const OccupancyMap& map,
                                  std::vector<ScalarMeasurement>& scratch) {
  Belief<N> next = start;
  propagator.propagate(edge, map, next, scratch);
  return next;
}

// The guidance modes of a move share their filter: an edge propagated right after the other
// guidance mode's from the same belief replays that one's filter (GuidanceRunCache's memo) and must
// give the same bits as computing it, for every navigation mode, in both orders, with and without
// the bias state; an edge from another belief must not replay.
template <int N>
void expect_filter_replay_is_bit_identical(const NavigationParams& nav) {
  EdgePropagator<N> propagator(nav, GuidanceParams{}, ExecutionModelKind::kJoint);
  const std::vector<Vec3> path = test_path();
  propagator.precompute_runs(edge_durations(path));
  const OccupancyMap map = flat_map();
  const auto same_bits = [](const Belief<N>& a, const Belief<N>& b) {
    return std::memcmp(a.P.data(), b.P.data(), sizeof(a.P)) == 0 &&
           std::memcmp(a.E.data(), b.E.data(), sizeof(a.E)) == 0 &&
           std::memcmp(a.C.data(), b.C.data(), sizeof(a.C)) == 0;
  };
  std::vector<ScalarMeasurement> scratch;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const auto navigation = NavigationMode(m);
    const std::array<std::vector<EdgeSpec>, 2> edges = {
        edges_seeing_landmarks(path, navigation, GuidanceMode::kWaypoint),
        edges_seeing_landmarks(path, navigation, GuidanceMode::kWallFollowing)};
    Belief<N> start = propagator.initial_belief(Vec3(2, 2, 2), Vec3(0.4, 0.4, 0.4));
    for (std::size_t e = 0; e < edges[0].size(); ++e) {
      for (int first = 0; first < 2; ++first) {
        const std::string what = std::string(to_string(navigation)) + " N=" + std::to_string(N) +
                                 " edge " + std::to_string(e) + " first " + std::to_string(first);
        std::array<Belief<N>, 2> computed;  // each with a cache of its own: nothing to replay
        for (int g = 0; g < 2; ++g) {
          GuidanceRunCache<N> own;
          computed[std::size_t(g)] = start;
          propagator.propagate(edges[std::size_t(g)][e], map, computed[std::size_t(g)], scratch,
                               nullptr, &own);
          EXPECT_EQ(own.filter_replays(), 0u) << what;
        }
        GuidanceRunCache<N> shared;
        std::array<Belief<N>, 2> paired = {start, start};
        const std::size_t a = std::size_t(first), b = 1 - std::size_t(first);
        propagator.propagate(edges[a][e], map, paired[a], scratch, nullptr, &shared);
        propagator.propagate(edges[b][e], map, paired[b], scratch, nullptr, &shared);
        // Optical flow and landmarks update at every sub-step, INS never (nothing to share).
        const std::size_t replays = shared.filter_replays();
        if (navigation == NavigationMode::kOpticalFlow || navigation == NavigationMode::kLandmark) {
          EXPECT_EQ(replays, 1u) << what;
        } else if (navigation == NavigationMode::kIns) {
          EXPECT_EQ(replays, 0u) << what;
        } else {
          EXPECT_LE(replays, 1u) << what;
        }
        EXPECT_TRUE(same_bits(paired[0], computed[0])) << what;
        EXPECT_TRUE(same_bits(paired[1], computed[1])) << what;
        // The filter is the guidance modes' common part, E is not.
        EXPECT_EQ(paired[0].P, paired[1].P) << what;
        EXPECT_NE(paired[0].E, paired[1].E) << what;
        // Another start belief (the same edge): computed, not replayed.
        Belief<N> other = start;
        other.P(0, 0) *= 1.5;
        propagator.propagate(edges[b][e], map, other, scratch, nullptr, &shared);
        EXPECT_EQ(shared.filter_replays(), replays) << what;
        EXPECT_NE(other.P, paired[b].P) << what;
      }
      start = computed_start_for_next(start, propagator, edges[0][e], map, scratch);
    }
  }
}

TEST(JointModel, GuidanceModesOfAMoveShareTheirFilterBitForBit) {
  NavigationParams nav;
  expect_filter_replay_is_bit_identical<6>(nav);
  nav.bias_state = true;
  nav.initial_bias_std = 0.1;
  expect_filter_replay_is_bit_identical<9>(nav);
}

// docs/model.md section 5: INS-only waypoint flight from P_start (2 m, 0.4 m/s) for 10 s gives a
// position sigma of about 6 m under `paper` and about 16 m under `joint`.
TEST(ExecutionModels, InsOnlyTenSecondsMatchesModelMd) {
  std::vector<Vec3> straight;
  for (int k = 0; k <= 10; ++k) straight.push_back(Vec3(3.5 * k, 0, 12));
  const auto edges = edges_of(straight, NavigationMode::kIns, GuidanceMode::kWaypoint);
  double sigma[2] = {0, 0};
  for (const ExecutionModelKind kind : {ExecutionModelKind::kPaper, ExecutionModelKind::kJoint}) {
    const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{}, kind);
    const Belief<6> end =
        fly(propagator, edges, propagator.initial_belief(Vec3::Constant(2), Vec3::Constant(0.4)));
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(end.E(a, a), end.E(0, 0));
    sigma[int(kind)] = std::sqrt(end.E(0, 0));
  }
  // Measured: paper 6.363 m, joint 16.361 m.
  EXPECT_NEAR(sigma[0], 6.36, 0.01);
  EXPECT_NEAR(sigma[1], 16.36, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Monte Carlo of the closed loop.

using Gain = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6>;
using StdVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// What every run shares at one sub-step: the reference, the filter gain (the simulated filter's
// covariance does not depend on the draws) and, under wall following, the wall geometry.
struct SimStep {
  double h = 0.1;
  Vec3 reference_start = Vec3::Zero();  // X* at the start of the sub-step
  Vec3 velocity = Vec3::Zero();         // V*
  Rows h_rows;                          // measurement rows at the end of the sub-step
  StdVec r_std;
  Gain gain;
  bool wall = false;
  Mat3 to_wall = Mat3::Identity();
  double wall_distance = 1.0;
};

struct MonteCarloSetup {
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  int runs = 4000;
};

void PrintTo(const MonteCarloSetup& setup, std::ostream* out) {
  *out << to_string(setup.navigation) << "/" << to_string(setup.guidance) << " x" << setup.runs;
}

// The simulated Kalman filter (batch form) on the linearized sensors, written from docs/model.md.
std::vector<SimStep> build_schedule(const std::vector<Vec3>& path, const MonteCarloSetup& setup,
                                    const Mat6& p0) {
  const double speed = 3.5, qa = 1.0;
  std::vector<SimStep> steps;
  Mat6 p = p0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec3 delta = path[k + 1] - path[k];
    const double duration = delta.norm() / speed;
    const int n = int(std::ceil(duration / 0.1 - 1e-9));
    for (int i = 1; i <= n; ++i) {
      SimStep s;
      s.h = duration / n;
      s.reference_start = path[k] + (double(i - 1) / n) * delta;
      s.velocity = speed * delta.normalized();
      const Vec3 position_end = path[k] + (double(i) / n) * delta;
      Mat6 phi = Mat6::Identity();
      phi.topRightCorner<3, 3>() = s.h * Mat3::Identity();
      p = phi * p * phi.transpose();
      p.bottomRightCorner<3, 3>() += qa * s.h * Mat3::Identity();
      if (setup.navigation == NavigationMode::kGps && i % 5 == 0) {
        s.h_rows = Rows::Identity(6, 6);
        s.r_std.resize(6);
        s.r_std << 0.2, 0.2, 0.5, 0.1, 0.1, 0.2;
      } else if (setup.navigation == NavigationMode::kOpticalFlow) {
        const double height = position_end.z();  // flat ground at z = 0
        s.h_rows = Rows::Zero(3, 6);
        s.h_rows.block<3, 1>(0, 2) = -s.velocity / (height * height);
        s.h_rows.block<3, 3>(0, 3) = Mat3::Identity() / height;
        s.r_std.resize(3);
        s.r_std << 0.02, 0.02, 0.04;
      }
      if (s.h_rows.rows() > 0) {
        const MatX r = MatX(s.r_std.cwiseProduct(s.r_std).asDiagonal());
        const MatX hm = s.h_rows;
        const MatX gain = p * hm.transpose() * (hm * p * hm.transpose() + r).inverse();
        s.gain = gain;
        p = (Mat6::Identity() - gain * hm) * p;
        p = 0.5 * (p + p.transpose()).eval();
      }
      if (setup.guidance == GuidanceMode::kWallFollowing) {
        const Wall wall = wall_for(path[k + 1]);
        s.wall = true;
        s.wall_distance = wall.distance;
        // x along the wall, y toward the wall (-n), z up.
        s.to_wall.row(0) = Vec3(-wall.normal.y(), wall.normal.x(), 0.0);
        s.to_wall.row(1) = -wall.normal;
        s.to_wall.row(2) = Vec3::UnitZ();
      }
      steps.push_back(s);
    }
  }
  return steps;
}

struct SampleCovariance {
  Mat6 covariance = Mat6::Zero();
  int runs = 0;
};

SampleCovariance simulate(const std::vector<Vec3>& path, const MonteCarloSetup& setup,
                          const Vec3& position_std, const Vec3& velocity_std, std::uint64_t seed) {
  Vec6 prior_std;
  prior_std << position_std, velocity_std;
  const Mat6 p0 = prior_std.cwiseProduct(prior_std).asDiagonal();
  const std::vector<SimStep> steps = build_schedule(path, setup, p0);
  const double kp = 0.1, kd = 1.4 * std::sqrt(0.1), qa = 1.0;
  const double range_std = 0.1;
  const Vec3 flow_std_wall(0.02, 0.04, 0.02);  // along the wall, normal, vertical

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto draw3 = [&] { return Vec3(normal(rng), normal(rng), normal(rng)); };

  Vec6 sum = Vec6::Zero();
  Mat6 sum_sq = Mat6::Zero();
  for (int run = 0; run < setup.runs; ++run) {
    // The vehicle believes it is on the reference; the truth is off by -x~0.
    Vec3 x_hat = steps.front().reference_start, v_hat = steps.front().velocity;
    Vec3 x = x_hat - position_std.cwiseProduct(draw3());
    Vec3 v = v_hat - velocity_std.cwiseProduct(draw3());
    Vec3 reference = x_hat, reference_velocity = v_hat;
    for (const SimStep& s : steps) {
      reference = s.reference_start;
      reference_velocity = s.velocity;
      Vec3 accel;
      if (!s.wall) {
        accel = -kp * (x_hat - reference) - kd * (v_hat - reference_velocity);
      } else {
        // Wall sensors: range error d~ and optical-flow error v~ (wall frame), linearized at
        // the nominal distance and velocity: zeta = [Y~; V~] = [-d~; d v~ + d~ V_W / d].
        const double d = s.wall_distance;
        const double range_error = range_std * normal(rng);
        const Vec3 flow_error = flow_std_wall.cwiseProduct(draw3());
        const Vec3 v_wall_nominal = s.to_wall * reference_velocity;
        const double y_error = -range_error;
        const Vec3 v_error = d * flow_error + range_error * v_wall_nominal / d;
        // Measured minus reference, in the wall frame.
        const double y_measured = (s.to_wall * (x - reference)).y() - y_error;
        const Vec3 v_measured = s.to_wall * (v - reference_velocity) - v_error;
        const Vec3 accel_wall = Vec3(0.0, -kp * y_measured, 0.0) - kd * v_measured;
        accel = s.to_wall.transpose() * accel_wall;
      }
      // Truth (no disturbance: Qg = 0) and the INS integrating a noisy accelerometer.
      const Vec3 accel_measured = accel + std::sqrt(qa / s.h) * draw3();
      x += s.h * v;
      v += s.h * accel;
      x_hat += s.h * v_hat;
      v_hat += s.h * accel_measured;
      if (s.h_rows.rows() > 0) {
        Vec6 truth, estimate;
        truth << x, v;
        estimate << x_hat, v_hat;
        StdVec noise(s.r_std.rows());
        for (int k = 0; k < noise.rows(); ++k) noise(k) = s.r_std(k) * normal(rng);
        const StdVec innovation = s.h_rows * (truth - estimate) + noise;
        const Vec6 correction = s.gain * innovation;
        x_hat += correction.head<3>();
        v_hat += correction.tail<3>();
      }
    }
    const Vec3 reference_end = reference + steps.back().h * reference_velocity;
    Vec6 e;
    e << x - reference_end, v - reference_velocity;
    sum += e;
    sum_sq += e * e.transpose();
  }
  SampleCovariance result;
  result.runs = setup.runs;
  const Vec6 mean = sum / setup.runs;
  result.covariance = (sum_sq - setup.runs * mean * mean.transpose()) / (setup.runs - 1);
  return result;
}

// Largest |S_ij - E_ij| in units of the standard error of a sample covariance entry,
// sqrt((E_ii E_jj + E_ij^2) / n) for Gaussian samples.
double worst_standard_error(const SampleCovariance& sample, const Mat6& model) {
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      const double se =
          std::sqrt((model(i, i) * model(j, j) + model(i, j) * model(i, j)) / sample.runs);
      worst = std::max(worst, std::abs(sample.covariance(i, j) - model(i, j)) / se);
    }
  }
  return worst;
}

Mat6 model_covariance(ExecutionModelKind kind, const MonteCarloSetup& setup) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{}, kind);
  const auto edges = edges_of(test_path(), setup.navigation, setup.guidance);
  return fly(propagator, edges, propagator.initial_belief(Vec3::Constant(2.0), Vec3::Constant(0.4)))
      .E;
}

class JointModelMonteCarlo : public ::testing::TestWithParam<MonteCarloSetup> {};

TEST_P(JointModelMonteCarlo, SampleCovarianceOfTheFlownErrorMatchesE) {
  const MonteCarloSetup setup = GetParam();
  const Mat6 joint = model_covariance(ExecutionModelKind::kJoint, setup);
  const SampleCovariance sample =
      simulate(test_path(), setup, Vec3::Constant(2.0), Vec3::Constant(0.4), 20240611);
  EXPECT_LT(worst_standard_error(sample, joint), 4.0) << "model:\n"
                                                      << joint << "\nMonte Carlo:\n"
                                                      << sample.covariance;
}

INSTANTIATE_TEST_SUITE_P(
    Modes, JointModelMonteCarlo,
    ::testing::Values(MonteCarloSetup{NavigationMode::kIns, GuidanceMode::kWaypoint, 4000},
                      MonteCarloSetup{NavigationMode::kGps, GuidanceMode::kWaypoint, 4000},
                      MonteCarloSetup{NavigationMode::kOpticalFlow, GuidanceMode::kWaypoint, 4000},
                      MonteCarloSetup{NavigationMode::kIns, GuidanceMode::kWallFollowing, 4000}),
    [](const auto& param_info) {
      return std::string(to_string(param_info.param.navigation)) + "_" +
             std::string(to_string(param_info.param.guidance));
    });

// The same Monte Carlo rejects the paper's model in INS-only flight (docs/model.md: it is
// optimistic), which also shows the comparison above has the power to fail.
TEST(PaperModelMonteCarlo, IsOptimisticInInsOnlyFlight) {
  const MonteCarloSetup setup{NavigationMode::kIns, GuidanceMode::kWaypoint, 4000};
  const Mat6 paper = model_covariance(ExecutionModelKind::kPaper, setup);
  const SampleCovariance sample =
      simulate(test_path(), setup, Vec3::Constant(2.0), Vec3::Constant(0.4), 99);
  EXPECT_GT(worst_standard_error(sample, paper), 20.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(paper(a, a), 0.5 * sample.covariance(a, a));
}

TEST(EdgePropagatorDeathTest, WallFollowingWithoutAWallAborts) {
  const EdgePropagator<6> propagator(NavigationParams{}, GuidanceParams{},
                                     ExecutionModelKind::kJoint);
  EdgeSpec edge;
  edge.to = Vec3(3.5, 0, 0);
  edge.guidance = GuidanceMode::kWallFollowing;
  const OccupancyMap map = flat_map();
  Belief<6> belief;
  std::vector<ScalarMeasurement> scratch;
  EXPECT_DEATH(propagator.propagate(edge, map, belief, scratch), "wall following needs a wall");
}

}  // namespace
}  // namespace corridor
