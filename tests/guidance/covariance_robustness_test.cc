// Issue 7, item 5: P and E stay symmetric positive semi-definite along any path, and under the
// joint model so does the joint covariance [E C; C^T P] of flown error and estimation error: on
// long INS-only flights (10 000 sub-steps, with and without the precomputed run transfers) and
// on flights through every navigation and guidance mode with extreme but valid noise settings,
// for the 6-state and the 9-state (bias) filter and both execution models.
//
// Checked after every edge: every entry finite; symmetric to 1e-12 of the largest entry; the
// smallest eigenvalue >= -1e-9 of the largest magnitude.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "corridor/core/wall.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/map/lattice.h"

namespace corridor {
namespace {

// Terrain for optical flow: flat ground at z = 0 (heights are read from the nearest column,
// clamped into the lattice, so a small lattice serves a long flight).
OccupancyMap flat_map() {
  OccupancyMap map(LatticeGeometry{Vec3(-10, -10, 0), Vec3(2, 2, 3), NodeIndex{20, 20, 10}});
  apply_flat_terrain(map, 0.0);
  return map;
}

// Why `m` is not a symmetric PSD matrix to the tolerances above, or empty.
template <class Matrix>
std::string psd_problem(const Matrix& m) {
  if (!m.allFinite()) return "not finite";
  const double scale = m.cwiseAbs().maxCoeff();
  if (scale == 0.0) return {};
  const double asymmetry = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * scale) {
    std::ostringstream s;
    s << "asymmetric: |m - m^T| = " << asymmetry << " for max |m| = " << scale;
    return s.str();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(0.5 * (m + m.transpose()),
                                                    Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  if (smallest < -1e-9 * largest) {
    std::ostringstream s;
    s << "indefinite: smallest eigenvalue " << smallest << ", largest " << largest;
    return s.str();
  }
  return {};
}

template <int N>
Eigen::Matrix<double, 6 + N, 6 + N> joint_covariance(const Belief<N>& b) {
  Eigen::Matrix<double, 6 + N, 6 + N> j;
  j.template topLeftCorner<6, 6>() = b.E;
  j.template topRightCorner<6, N>() = b.C;
  j.template bottomLeftCorner<N, 6>() = b.C.transpose();
  j.template bottomRightCorner<N, N>() = b.P;
  return j;
}

struct Case {
  std::string name;
  NavigationParams navigation;
  GuidanceParams guidance;
  Vec3 position_std = Vec3::Constant(2.0);
  Vec3 velocity_std = Vec3::Constant(0.4);
};

// A zigzag at 12-15 m above the ground, y in [0, 2], with the wall y = 12 (normal -y) on its
// side; edges of 3.5 to 4.6 m (10 to 14 sub-steps at 3.5 m/s), the modes of `mode_of(edge)`.
template <class ModeOf>
std::vector<EdgeSpec> zigzag(int edges, const std::vector<Vec3>& landmarks, ModeOf mode_of) {
  std::vector<EdgeSpec> out;
  Vec3 at(0, 0, 12);
  for (int k = 0; k < edges; ++k) {
    const Vec3 next(at.x() + 3.5, (k % 4 == 1) ? 2.0 : 0.0, (k % 6 < 3) ? 12.0 : 15.0);
    EdgeSpec edge;
    edge.from = at;
    edge.to = next;
    const auto [navigation, guidance] = mode_of(k);
    edge.navigation = navigation;
    edge.guidance = guidance;
    if (guidance == GuidanceMode::kWallFollowing) {
      edge.reference =
          to_reference(Wall{Vec3(0, -1, 0), 12.0 - next.y(), Vec3(next.x(), 12.0, next.z())});
    }
    edge.landmarks = landmarks;
    out.push_back(edge);
    at = next;
  }
  return out;
}

// Flies `edges` and checks the belief after each; returns the number of edges flown.
template <int N>
void expect_psd_along(const EdgePropagator<N>& propagator, const std::vector<EdgeSpec>& edges,
                      const Case& c, const std::string& what) {
  const OccupancyMap map = flat_map();
  Belief<N> belief = propagator.initial_belief(c.position_std, c.velocity_std);
  std::vector<ScalarMeasurement> scratch;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    propagator.propagate(edges[k], map, belief, scratch);
    const std::string where = what + ", edge " + std::to_string(k) + " (" +
                              std::string(to_string(edges[k].navigation)) + ", " +
                              std::string(to_string(edges[k].guidance)) + ")";
    const std::string p = psd_problem(belief.P);
    ASSERT_TRUE(p.empty()) << "P " << p << " at " << where << "\nP =\n" << belief.P;
    const std::string e = psd_problem(belief.E);
    ASSERT_TRUE(e.empty()) << "E " << e << " at " << where << "\nE =\n" << belief.E;
    if (propagator.kind() == ExecutionModelKind::kJoint) {
      const std::string j = psd_problem(joint_covariance(belief));
      ASSERT_TRUE(j.empty()) << "[E C; C^T P] " << j << " at " << where << "\nE =\n"
                             << belief.E << "\nC =\n"
                             << belief.C << "\nP =\n"
                             << belief.P;
    }
  }
}

std::vector<Case> extreme_cases() {
  std::vector<Case> cases;
  cases.push_back({"benchmark values", {}, {}});
  Case c{"accel_std 1e-6", {}, {}};
  c.navigation.accel_std = 1e-6;
  cases.push_back(c);
  c = {"accel_std 1e3", {}, {}};
  c.navigation.accel_std = 1e3;
  cases.push_back(c);
  c = {"gps_std 1e-6", {}, {}};
  c.navigation.gps_std = {1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6};
  cases.push_back(c);
  c = {"gps_std 1e-6 every sub-step, accel_std 1e3", {}, {}};
  c.navigation.gps_std = {1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6};
  c.navigation.gps_period_substeps = 1;
  c.navigation.accel_std = 1e3;
  cases.push_back(c);
  c = {"optical_flow_std 1e6", {}, {}};
  c.navigation.optical_flow_std = {1e6, 1e6, 1e6};
  cases.push_back(c);
  c = {"optical_flow_std 1e-9", {}, {}};
  c.navigation.optical_flow_std = {1e-9, 1e-9, 1e-9};
  cases.push_back(c);
  c = {"landmark_std 1e-9", {}, {}};
  c.navigation.landmark_std = 1e-9;
  cases.push_back(c);
  c = {"range_std 1e-9, process_std 10", {}, {}};
  c.guidance.range_std = 1e-9;
  c.guidance.process_std = 10.0;
  cases.push_back(c);
  c = {"stiff gains kp 100, kd 0.01", {}, {}};
  c.guidance.kp = 100.0;
  c.guidance.kd = 0.01;
  cases.push_back(c);
  c = {"no initial uncertainty", {}, {}};
  c.position_std = Vec3::Zero();
  c.velocity_std = Vec3::Zero();
  cases.push_back(c);
  c = {"initial std 1e4 m, 1e-9 m/s", {}, {}};
  c.position_std = Vec3(1e4, 1e-9, 1e4);
  c.velocity_std = Vec3(1e-9, 1e3, 1e-9);
  cases.push_back(c);
  c = {"substep 1e-3 s", {}, {}};
  c.navigation.substep_s = 1e-3;
  cases.push_back(c);
  return cases;
}

const std::vector<Vec3> kLandmarks = {Vec3(20, 6, 0), Vec3(60, -4, 0), Vec3(140, 3, 0),
                                      Vec3(300, 0, 0), Vec3(700, 8, 0)};

// Every registered navigation mode (the extensions such as vio included) under waypoint, then
// under wall following, five edges each.
std::pair<NavigationMode, GuidanceMode> mode_cycle(int edge) {
  const int block = edge / 5;
  return {NavigationMode(block % kNavigationModeCount),
          (block / kNavigationModeCount) % 2 == 0 ? GuidanceMode::kWaypoint
                                                  : GuidanceMode::kWallFollowing};
}

std::pair<NavigationMode, GuidanceMode> ins_waypoint(int) {
  return {NavigationMode::kIns, GuidanceMode::kWaypoint};
}

template <int N>
void expect_psd_with_extreme_noise(NavigationParams base_changes(NavigationParams),
                                   ExecutionModelKind kind, const std::vector<Case>& cases) {
  for (Case c : cases) {
    c.navigation = base_changes(c.navigation);
    // Fewer edges at the tiny sub-step: the same number of sub-steps.
    const int edges = c.navigation.substep_s < 0.01 ? 8 : 160;
    const EdgePropagator<N> propagator(c.navigation, c.guidance, kind);
    std::string what = c.name + ", N = " + std::to_string(N);
    if (c.navigation.bias_state) {
      what += " (initial bias std " + std::to_string(c.navigation.initial_bias_std) + ")";
    }
    what += ", " + std::string(to_string(kind));
    expect_psd_along(propagator, zigzag(edges, kLandmarks, mode_cycle), c, what);
  }
}

NavigationParams unchanged(NavigationParams n) { return n; }
NavigationParams with_bias(NavigationParams n) {
  n.bias_state = true;
  n.initial_bias_std = 0.1;
  return n;
}
NavigationParams with_extreme_bias(NavigationParams n) {
  n.bias_state = true;
  n.initial_bias_std = 1e3;
  n.bias_walk_std = 1e-9;
  return n;
}

// The cases of extreme_cases() but the stiff gains, which the scenario reader refuses (the
// DISABLED_ test below).
std::vector<Case> passing_cases() {
  std::vector<Case> out;
  for (const Case& c : extreme_cases()) {
    if (c.name != "stiff gains kp 100, kd 0.01") {
      out.push_back(c);
    }
  }
  return out;
}

std::vector<Case> named(const std::string& name) {
  std::vector<Case> out;
  for (const Case& c : extreme_cases()) {
    if (c.name == name) out.push_back(c);
  }
  return out;
}

TEST(CovarianceRobustness, JointModelKeepsPEAndTheJointCovariancePsdUnderExtremeNoise) {
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kJoint, passing_cases());
  expect_psd_with_extreme_noise<9>(with_bias, ExecutionModelKind::kJoint, passing_cases());
  expect_psd_with_extreme_noise<9>(with_extreme_bias, ExecutionModelKind::kJoint, passing_cases());
}

// The paper model keeps P and E PSD through every mode with the benchmark's noise.
TEST(CovarianceRobustness, PaperModelKeepsPAndEPsdWithTheBenchmarkNoise) {
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kPaper,
                                   named("benchmark values"));
  expect_psd_with_extreme_noise<9>(with_bias, ExecutionModelKind::kPaper,
                                   named("benchmark values"));
}

// Found by this test (issue 7, item 5) and fixed: a GPS fix far more precise than the prior
// lost its own noise term and left P indefinite. With accel_std 1e3 and gps_std 1e-6 at every
// sub-step (gps_period_substeps 1), the prior variance before an update is ~1e3 m^2 and
// R = 1e-12 m^2; the expanded Joseph form P + (s k_c - p_c) k - k_c p cancelled P_xx against
// k_x p_x (k_x = 1 to the last bit) and lost R k k^T in the rounding: after edge 25 (GPS, wall
// following; N = 6, joint model) P was [[-1.95e-23, -1.33e-18], [-1.33e-18, -1.95e-23]] in its
// x-y block instead of ~1e-12 I. NavigationFilter::update now forms the product
// (I - k h) P (I - k h)^T + R k k^T in two steps, which keeps R.
// With vio in the cycle the same case still failed (session 6): after edge 30 (GPS, wall
// following) P_zz was -1.7e-10 with R = 1e-12, because the position fix leaves cross terms with a
// rounding error of ~1e-16 of the prior (~1e6 m^2), far above the posterior's scale, and the
// velocity fix then subtracts their square over a tiny variance. An update whose R is below 1e-8
// of its innovation variance is now followed by a PSD check and, when it fails, the nearest PSD
// matrix (navigation_model.cc, kRoundingDominatedNoiseShare).
TEST(CovarianceRobustness, GpsFarMorePreciseThanThePriorKeepsPPsd) {
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kJoint,
                                   named("gps_std 1e-6 every sub-step, accel_std 1e3"));
  expect_psd_with_extreme_noise<9>(with_bias, ExecutionModelKind::kJoint,
                                   named("gps_std 1e-6 every sub-step, accel_std 1e3"));
}

// Gains for which the explicit-Euler closed loop at the 0.1 s sub-step is unstable
// (|1 + h lambda| > 1 for a root lambda of s^2 + kd s + kp; kp = 100, kd = 0.01 gives 1.41)
// make E grow without bound: not finite after edge 89 under the joint model, indefinite after
// edge 0 under the paper model. The scenario reader refuses them (tests/io/hostile_input_test.cc,
// "unstable guidance gains"); this pins down why, and stays disabled: the propagator itself
// takes any gains.
TEST(CovarianceRobustness, DISABLED_StiffGainsKeepEFiniteAndPsd) {
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kJoint,
                                   named("stiff gains kp 100, kd 0.01"));
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kPaper,
                                   named("stiff gains kp 100, kd 0.01"));
}

// Found by this test: the paper model's step E <- E + h (A E + E A^T + ...) (equations 12 and
// 19, an Euler step of a Lyapunov equation) is (I + h A) E (I + h A)^T - h^2 A E A^T + ..., not
// PSD once E is anisotropic enough for the h^2 term to exceed its small eigenvalues. With valid
// but extreme noise (accel_std 1e-6: smallest eigenvalue -3.5e-5 of 0.029 after edge 46 (GPS,
// waypoint), N = 6; optical_flow_std 1e6; initial std (1e4, 1e-9, 1e4) m and (1e-9, 1e3, 1e-9)
// m/s; initial bias std 1e3 m/s^2) E became indefinite. The propagator now ends every paper
// edge with the nearest PSD matrix when E is not positive definite (execution_model.cc,
// nearest_psd); the joint model never needed it.
TEST(CovarianceRobustness, PaperModelKeepsEPsdUnderExtremeNoise) {
  expect_psd_with_extreme_noise<6>(unchanged, ExecutionModelKind::kPaper, passing_cases());
  expect_psd_with_extreme_noise<9>(with_bias, ExecutionModelKind::kPaper, passing_cases());
  expect_psd_with_extreme_noise<9>(with_extreme_bias, ExecutionModelKind::kPaper, passing_cases());
}

// 1000 edges of 10 sub-steps: 10 000 sub-steps (about 17 minutes) of INS-only flight.
template <int N>
void expect_psd_on_a_long_ins_flight(const NavigationParams& navigation) {
  const std::vector<EdgeSpec> edges = zigzag(1000, {}, ins_waypoint);
  std::vector<double> durations;
  for (const EdgeSpec& e : edges) durations.push_back((e.to - e.from).norm() / e.speed);
  const Case c{"long INS-only flight", navigation, {}};
  for (const ExecutionModelKind kind : {ExecutionModelKind::kPaper, ExecutionModelKind::kJoint}) {
    EdgePropagator<N> propagator(navigation, GuidanceParams{}, kind);
    const std::string what = "accel_std " + std::to_string(navigation.accel_std) +
                             ", N = " + std::to_string(N) + ", " + std::string(to_string(kind));
    expect_psd_along(propagator, edges, c, what + ", sub-step loop");
    propagator.precompute_runs(durations);  // the planner's fast path (joint only)
    expect_psd_along(propagator, edges, c, what + ", run transfers");
  }
}

TEST(CovarianceRobustness, LongInsOnlyFlightsStayPositiveSemiDefinite) {
  NavigationParams navigation;
  expect_psd_on_a_long_ins_flight<6>(navigation);
  navigation.accel_std = 1e3;
  expect_psd_on_a_long_ins_flight<6>(navigation);
  navigation.accel_std = 1e-6;
  expect_psd_on_a_long_ins_flight<6>(navigation);
  expect_psd_on_a_long_ins_flight<9>(with_bias(NavigationParams{}));
}

}  // namespace
}  // namespace corridor
