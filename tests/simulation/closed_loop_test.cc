#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/flight.h"
#include "corridor/simulation/simulation_report.h"
#include "corridor/simulation/simulator.h"
#include "corridor/simulation/statistics.h"
#include "support/scenarios.h"

// The test that shows the joint model is right: on straight segments of every navigation and
// guidance mode, the covariances it predicts agree with a Monte Carlo of the closed loop within
// the statistical bounds of the number of runs; and the paper model's optimism in INS-only flight
// is measured.

namespace corridor {
namespace {

constexpr std::size_t kRuns = 2000;
// Many statistics are checked per test; each at a confidence that keeps the family's false
// alarm rate near 1 %.
constexpr double kConfidence = 0.9995;
constexpr double kStandardErrors = 5.0;

// A flat field with a long building on the +y side: its face at y = 39 lies 9 m from the flight
// line y = 30 (z = 12), within wall-following range; landmarks on the ground every 6 m, 3 m to
// either side of the line.
Scenario field_scenario() {
  Scenario s = testing::empty_scenario({61, 31, 8}, Vec3(2, 2, 3));
  s.name = "sim-field";
  s.modes = ModeSet::all();  // the paper's modes and every registered extension
  s.boxes.push_back({Vec3(0, 40, 0), Vec3(120, 60, 21), Label::kBuilding});
  for (int k = 0; k <= 20; ++k) {
    s.landmarks.push_back(Vec3(6.0 * k, k % 2 == 0 ? 27.0 : 33.0, 0.0));
  }
  s.start = Vec3(10, 30, 12);
  s.goal = Vec3(80, 30, 12);
  return s;
}

const PlanningSession& field_session() {
  static const PlanningSession session(field_scenario());
  return session;
}

// The same field with a small initial uncertainty (0.3 m, 0.1 m/s): the regime in which the
// camera measurements (optical flow V / h_g, landmark image coordinates at 12 m) are close to
// linear over the errors, as docs/model.md section 4 assumes.
const PlanningSession& linear_field_session() {
  static const PlanningSession session([] {
    Scenario s = field_scenario();
    s.vehicle.initial_position_std = Vec3::Constant(0.3);
    s.vehicle.initial_velocity_std = Vec3::Constant(0.1);
    return s;
  }());
  return session;
}

// Nodes i = 5, 10, ..., 40 of the line j = 15, k = 4: seven collinear 10 m legs (20 s).
std::vector<PathStep> straight_steps(NavigationMode navigation, GuidanceMode guidance,
                                     int legs = 7) {
  std::vector<PathStep> steps;
  for (int l = 0; l <= legs; ++l)
    steps.push_back({NodeIndex{5 + 5 * l, 15, 4}, navigation, guidance});
  return steps;
}

struct Flown {
  Flight flight;
  MonteCarloResult mc;
  FlightReport report;
};

Flown fly(const PlanningSession& session, std::span<const PathStep> steps,
          SimulationOptions options = {}) {
  Result<Flight> flight = flight_from_steps(session, steps, "test");
  EXPECT_TRUE(flight.ok()) << (flight.ok() ? "" : flight.error().message);
  options.runs = kRuns;
  options.threads = 2;
  Result<MonteCarloResult> mc = simulate_flight(session.context(), *flight, options);
  EXPECT_TRUE(mc.ok()) << (mc.ok() ? "" : mc.error().message);
  FlightReport report = summarize_flight(*flight, *mc, kConfidence);
  return {std::move(*flight), std::move(*mc), std::move(report)};
}

// Sample Cov(e, x~) at a node.
Mat6 sample_cross(const MonteCarloResult& mc, std::size_t node) {
  Vec6 me = Vec6::Zero(), mx = Vec6::Zero();
  for (std::size_t r = 0; r < mc.runs; ++r) {
    me += mc.error(r, node).e;
    mx += mc.error(r, node).xtilde;
  }
  me /= double(mc.runs);
  mx /= double(mc.runs);
  Mat6 c = Mat6::Zero();
  for (std::size_t r = 0; r < mc.runs; ++r) {
    c += (mc.error(r, node).e - me) * (mc.error(r, node).xtilde - mx).transpose();
  }
  return c / double(mc.runs - 1);
}

// Element (i, j) of a sample covariance of R Gaussian runs has standard error
// sqrt((A_ii B_jj + C_ij^2) / R), A and B the covariances of the two factors, C theirs.
void expect_matrix_within(const Mat6& sample, const Mat6& predicted, const Mat6& a, const Mat6& b,
                          const std::string& what) {
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double se =
          std::sqrt((a(i, i) * b(j, j) + predicted(i, j) * predicted(i, j)) / double(kRuns));
      EXPECT_NEAR(sample(i, j), predicted(i, j), kStandardErrors * se + 1e-12)
          << what << " (" << i << ", " << j << ")";
    }
  }
}

// Every check of the joint model and of the filter at every node after the start.
void expect_joint_consistent(const Flown& f, const std::string& label) {
  const Interval nees = mean_nees_bounds(6, kRuns, kConfidence);
  const Interval nees_position = mean_nees_bounds(3, kRuns, kConfidence);
  const double p0 = two_sigma_probability();
  const double z = normal_quantile(0.5 * (1.0 + kConfidence));
  const double share_tolerance = z * std::sqrt(p0 * (1.0 - p0) / double(kRuns));
  for (std::size_t k = 1; k < f.report.nodes.size(); ++k) {
    const NodeConsistency& n = f.report.nodes[k];
    const std::string at = label + ", node " + std::to_string(k);
    ASSERT_TRUE(n.joint.defined) << at;
    EXPECT_TRUE(nees.contains(n.joint.nees_mean)) << at << ": NEES " << n.joint.nees_mean;
    EXPECT_TRUE(nees_position.contains(n.joint.nees_position_mean))
        << at << ": position NEES " << n.joint.nees_position_mean;
    EXPECT_NEAR(n.joint.inside_2sigma, p0, share_tolerance) << at;
    EXPECT_TRUE(nees.contains(n.localization.nees_mean))
        << at << ": localization NEES " << n.localization.nees_mean;
    const NodePrediction& p = n.prediction;
    expect_matrix_within(n.sample_cov_e, p.E_joint, p.E_joint, p.E_joint, at + " Cov(e)");
    expect_matrix_within(n.sample_cov_xtilde, p.P, p.P, p.P, at + " Cov(x~)");
    expect_matrix_within(sample_cross(f.mc, k), p.C_joint, p.E_joint, p.P, at + " Cov(e, x~)");
    // No bias beyond a tenth of a sigma (the landmark EKF flies ~0.1 sigma low, a known EKF
    // bias of projective measurements; NEES and 2-sigma shares above include any bias).
    for (int i = 0; i < 6; ++i) {
      const double sigma = std::sqrt(p.E_joint(i, i));
      EXPECT_NEAR(n.mean_e(i), 0.0,
                  kStandardErrors * sigma / std::sqrt(double(kRuns)) + 0.1 * sigma)
          << at << " mean e " << i;
    }
  }
}

void print_summary(const Flown& f, const std::string& label) {
  const NodeConsistency& last = f.report.nodes.back();
  std::printf(
      "%-28s t=%5.1f s  sigma_pos MC %.3f joint %.3f paper %.3f  NEES joint %.2f paper "
      "%.2f  in2s joint %.3f paper %.3f  loc NEES %.2f\n",
      label.c_str(), last.prediction.t_s,
      std::sqrt(last.sample_cov_e.topLeftCorner<3, 3>().trace()),
      std::sqrt(last.prediction.E_joint.topLeftCorner<3, 3>().trace()),
      std::sqrt(last.prediction.E_paper.topLeftCorner<3, 3>().trace()), last.joint.nees_mean,
      last.paper.nees_mean, last.joint.inside_2sigma, last.paper.inside_2sigma,
      last.localization.nees_mean);
}

// One straight-segment case: the modes, the filter the vehicle flies and the uncertainty regime.
// GPS and INS-only are linear (both filter variants are the same filter). The camera sensors are
// nonlinear; each is flown from 0.3 m, 0.1 m/s (at 12 m height a 2 m error is not small) with
// the filter variant that stays consistent with its linearized model: optical flow linearized on
// the reference (the default), landmarks with the EKF. Test NonlinearSensors measures the other
// combinations and the benchmark's 2 m.
struct ModeCase {
  NavigationMode navigation;
  GuidanceMode guidance;
  FilterLinearization filter = FilterLinearization::kNominal;
  bool linear_regime = false;
};

void PrintTo(const ModeCase& c, std::ostream* out) {
  *out << to_string(c.navigation) << "/" << to_string(c.guidance) << ", filter "
       << to_string(c.filter) << (c.linear_regime ? ", 0.3 m start" : ", 2 m start");
}

class StraightSegment : public ::testing::TestWithParam<ModeCase> {};

TEST_P(StraightSegment, JointModelAgreesWithMonteCarlo) {
  const ModeCase c = GetParam();
  const std::vector<PathStep> steps = straight_steps(c.navigation, c.guidance);
  SimulationOptions options;
  options.filter_linearization = c.filter;
  const Flown f = fly(c.linear_regime ? linear_field_session() : field_session(), steps, options);
  const std::string label =
      std::string(to_string(c.navigation)) + "/" + std::string(to_string(c.guidance));
  print_summary(f, label);
  expect_joint_consistent(f, label);
}

constexpr FilterLinearization kEkf = FilterLinearization::kEstimate;
constexpr FilterLinearization kLkf = FilterLinearization::kNominal;

// The paper's modes with the filter each needs, then every registered extension under both
// guidance modes with the nominal linearization in the linear regime (docs/extending.md: a new
// mode is checked here without a line of its own; one that needs another filter variant adds
// its case).
std::vector<ModeCase> every_mode_case() {
  std::vector<ModeCase> cases = {
      ModeCase{NavigationMode::kIns, GuidanceMode::kWaypoint},
      ModeCase{NavigationMode::kGps, GuidanceMode::kWaypoint},
      ModeCase{NavigationMode::kOpticalFlow, GuidanceMode::kWaypoint, kLkf, true},
      ModeCase{NavigationMode::kLandmark, GuidanceMode::kWaypoint, kEkf, true},
      ModeCase{NavigationMode::kIns, GuidanceMode::kWallFollowing},
      ModeCase{NavigationMode::kGps, GuidanceMode::kWallFollowing},
      ModeCase{NavigationMode::kOpticalFlow, GuidanceMode::kWallFollowing, kLkf, true},
      ModeCase{NavigationMode::kLandmark, GuidanceMode::kWallFollowing, kEkf, true}};
  for (int m = kPaperNavigationModeCount; m < kNavigationModeCount; ++m) {
    for (int g = 0; g < kGuidanceModeCount; ++g) {
      cases.push_back(ModeCase{NavigationMode(m), GuidanceMode(g), kLkf, true});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryMode, StraightSegment, ::testing::ValuesIn(every_mode_case()),
                         [](const ::testing::TestParamInfo<ModeCase>& param_info) {
                           return std::string(to_string(param_info.param.navigation)) + "_" +
                                  std::string(to_string(param_info.param.guidance));
                         });

// A flight that switches modes: GPS waypoints, then INS-only wall following (the estimate drifts
// while the guidance ignores it), then an INS-only waypoint leg (the guidance now follows the
// drifted estimate: the cross-covariance C of the joint model carries it), then GPS again.
TEST(ModeSwitches, JointModelAgreesAcrossModeChanges) {
  std::vector<PathStep> steps = straight_steps(NavigationMode::kGps, GuidanceMode::kWaypoint);
  for (const int s : {3, 4}) {
    steps[std::size_t(s)].navigation = NavigationMode::kIns;
    steps[std::size_t(s)].guidance = GuidanceMode::kWallFollowing;
  }
  steps[5].navigation = NavigationMode::kIns;
  const Flown f = fly(field_session(), steps);
  print_summary(f, "gps-ins-wall-gps");
  expect_joint_consistent(f, "gps-ins-wall-gps");
}

// docs/model.md section 5: in INS-only flight the paper model's E is optimistic, because it treats the
// strongly time-correlated estimation error as white noise. Measured here after 10 s.
TEST(PaperModel, IsOptimisticInInsOnlyFlight) {
  // Nodes i = 5, 10, 15, 20, 23 (x = 10 ... 46 m): 36 m at 3.5 m/s, 10.3 s.
  std::vector<PathStep> steps = straight_steps(NavigationMode::kIns, GuidanceMode::kWaypoint, 3);
  steps.push_back({NodeIndex{23, 15, 4}, NavigationMode::kIns, GuidanceMode::kWaypoint});
  const Flown f = fly(field_session(), steps);
  const NodeConsistency& last = f.report.nodes.back();
  const double mc = std::sqrt(last.sample_cov_e.topLeftCorner<3, 3>().trace());
  const double joint = std::sqrt(last.prediction.E_joint.topLeftCorner<3, 3>().trace());
  const double paper = std::sqrt(last.prediction.E_paper.topLeftCorner<3, 3>().trace());
  std::printf(
      "INS-only after %.1f s: position sigma (sqrt tr) MC %.2f m, joint %.2f m, paper "
      "%.2f m; per axis MC %.2f/%.2f/%.2f, paper %.2f/%.2f/%.2f; NEES paper %.1f, in "
      "2-sigma paper %.3f\n",
      last.prediction.t_s, mc, joint, paper, std::sqrt(last.sample_cov_e(0, 0)),
      std::sqrt(last.sample_cov_e(1, 1)), std::sqrt(last.sample_cov_e(2, 2)),
      std::sqrt(last.prediction.E_paper(0, 0)), std::sqrt(last.prediction.E_paper(1, 1)),
      std::sqrt(last.prediction.E_paper(2, 2)), last.paper.nees_mean, last.paper.inside_2sigma);
  expect_joint_consistent(f, "ins 10 s");
  // The paper model is far outside the bounds the number of runs allows: optimistic.
  EXPECT_GT(last.paper.position_sigma_ratio, 1.5);
  EXPECT_GT(last.paper.nees_mean, mean_nees_bounds(6, kRuns, kConfidence).high);
  EXPECT_LT(last.paper.inside_2sigma, 0.5);
}

// Under GPS the estimation error decorrelates within a second, and the paper model's white-noise
// reading of it errs the other way: its E is pessimistic, the true position sigma about 3/4 of
// its (measured 0.74 after 20 s).
TEST(PaperModel, IsPessimisticUnderGps) {
  const Flown f =
      fly(field_session(), straight_steps(NavigationMode::kGps, GuidanceMode::kWaypoint));
  const NodeConsistency& last = f.report.nodes.back();
  std::printf("GPS after %.0f s: MC / paper position sigma %.3f, paper NEES %.2f\n",
              last.prediction.t_s, last.paper.position_sigma_ratio, last.paper.nees_mean);
  EXPECT_GT(last.paper.position_sigma_ratio, 0.6);
  EXPECT_LT(last.paper.position_sigma_ratio, 0.85);
  EXPECT_LT(last.paper.nees_mean, mean_nees_bounds(6, kRuns, kConfidence).low);
}

// At a corner the reference velocity turns. With the feedforward (default) the flown error stays
// zero-mean and the joint model holds after the turn; without it the turn leaves a deterministic
// transient in e that no covariance model contains.
TEST(Corners, FeedforwardKeepsTheErrorZeroMean) {
  std::vector<PathStep> steps;
  for (int l = 0; l <= 3; ++l)
    steps.push_back({NodeIndex{5 + 5 * l, 5, 4}, NavigationMode::kGps, GuidanceMode::kWaypoint});
  for (int l = 1; l <= 3; ++l)
    steps.push_back({NodeIndex{20, 5 + 3 * l, 4}, NavigationMode::kGps, GuidanceMode::kWaypoint});
  const Flown with = fly(field_session(), steps);
  expect_joint_consistent(with, "corner, feedforward");
  SimulationOptions options;
  options.corner_feedforward = false;
  const Flown without = fly(field_session(), steps, options);
  const NodeConsistency& after = without.report.nodes[4];  // one leg after the corner
  const double se = std::sqrt(after.prediction.E_joint(0, 0) / kRuns);
  EXPECT_GT(std::abs(after.mean_e(0)), 20.0 * se) << "no transient without feedforward?";
}

// Where the camera sensors leave the linear model, measured: the numbers docs/simulation.md
// states. Each claim is asserted against the bounds of the number of runs.
TEST(NonlinearSensors, MeasuredInconsistencies) {
  const Interval nees = mean_nees_bounds(6, kRuns, kConfidence);
  const std::vector<PathStep> flow =
      straight_steps(NavigationMode::kOpticalFlow, GuidanceMode::kWaypoint);
  const std::vector<PathStep> landmark =
      straight_steps(NavigationMode::kLandmark, GuidanceMode::kWaypoint);
  SimulationOptions ekf;
  ekf.filter_linearization = FilterLinearization::kEstimate;

  // Optical flow, EKF, even from 0.3 m: the scale (height and speed) drifts, the estimated
  // height above the truth on average.
  const Flown flow_ekf = fly(linear_field_session(), flow, ekf);
  const NodeConsistency& drift = flow_ekf.report.nodes.back();
  const double se_z = std::sqrt(drift.sample_cov_xtilde(2, 2) / kRuns);
  std::printf(
      "optical flow, EKF, 0.3 m start, 20 s: estimated height above the true one by "
      "%.2f m (+- %.2f) on average, speed by %.2f m/s; localization NEES %.1f, flown-error "
      "NEES %.1f (joint)\n",
      drift.mean_xtilde(2), se_z, drift.mean_xtilde(3), drift.localization.nees_mean,
      drift.joint.nees_mean);
  EXPECT_GT(drift.mean_xtilde(2), 10.0 * se_z);
  EXPECT_GT(drift.localization.nees_mean, nees.high);
  const Flown flow_ekf_wide = fly(field_session(), flow, ekf);
  std::printf(
      "optical flow, EKF, 2 m start, 20 s: localization NEES %.0f, mean height error "
      "%.2f m\n",
      flow_ekf_wide.report.nodes.back().localization.nees_mean,
      flow_ekf_wide.report.nodes.back().mean_xtilde(2));
  EXPECT_GT(flow_ekf_wide.report.nodes.back().localization.nees_mean, nees.high);

  // Optical flow linearized on the reference from the benchmark's 2 m: close under waypoint
  // guidance (a few per cent); under wall following the height is not held (Kp acts on the wall
  // distance only), the flown height error grows and V / h_g leaves the linear regime.
  const Flown flow_lkf = fly(field_session(), flow);
  const Flown flow_wall = fly(
      field_session(), straight_steps(NavigationMode::kOpticalFlow, GuidanceMode::kWallFollowing));
  const NodeConsistency& wp = flow_lkf.report.nodes.back();
  const NodeConsistency& wall = flow_wall.report.nodes.back();
  std::printf(
      "optical flow, reference-linearized, 2 m start, 20 s: waypoint localization NEES "
      "%.2f, flown-error NEES %.2f (joint); wall following localization NEES %.2f, "
      "vertical flown-error sigma %.2f m\n",
      wp.localization.nees_mean, wp.joint.nees_mean, wall.localization.nees_mean,
      std::sqrt(wall.sample_cov_e(2, 2)));
  EXPECT_NEAR(wp.localization.nees_mean, 6.0, 0.6);
  EXPECT_GT(wall.localization.nees_mean, nees.high);

  // Landmarks linearized on the reference: the 1.4 m flown error at 12 m depth is nonlinear
  // enough to make the filter overconfident; the EKF (StraightSegment) stays consistent.
  const Flown landmark_lkf = fly(linear_field_session(), landmark);
  const NodeConsistency& last = landmark_lkf.report.nodes.back();
  std::printf(
      "landmarks, reference-linearized, 0.3 m start, 20 s: localization NEES %.2f "
      "(consistent in [%.2f, %.2f])\n",
      last.localization.nees_mean, nees.low, nees.high);
  EXPECT_GT(last.localization.nees_mean, nees.high);

  // Landmarks, EKF, from the benchmark's 2 m: the first leg converges from far outside the linear
  // regime; later legs are consistent.
  const Flown landmark_ekf = fly(field_session(), landmark, ekf);
  const FlightReport& r = landmark_ekf.report;
  std::printf(
      "landmarks, EKF, 2 m start: localization NEES %.2f after the first leg (%.1f s), "
      "%.2f at %.0f s; mean vertical flown error %.2f m\n",
      r.nodes[1].localization.nees_mean, r.nodes[1].prediction.t_s,
      r.nodes.back().localization.nees_mean, r.nodes.back().prediction.t_s,
      r.nodes.back().mean_e(2));
  EXPECT_GT(r.nodes[1].localization.nees_mean, nees.high);
}

TEST(Determinism, SameSeedSameErrorsForAnyThreadCount) {
  const std::vector<PathStep> steps =
      straight_steps(NavigationMode::kLandmark, GuidanceMode::kWaypoint, 3);
  Result<Flight> flight = flight_from_steps(field_session(), steps, "test");
  ASSERT_TRUE(flight.ok());
  SimulationOptions options;
  options.runs = 64;
  options.seed = 9;
  std::vector<MonteCarloResult> results;
  for (const int threads : {1, 3}) {
    options.threads = threads;
    results.push_back(*simulate_flight(field_session().context(), *flight, options));
  }
  options.seed = 10;
  results.push_back(*simulate_flight(field_session().context(), *flight, options));
  ASSERT_EQ(results[0].errors.size(), results[1].errors.size());
  bool identical = true, differs = false;
  for (std::size_t i = 0; i < results[0].errors.size(); ++i) {
    identical = identical && results[0].errors[i].e == results[1].errors[i].e &&
                results[0].errors[i].xtilde == results[1].errors[i].xtilde;
    differs = differs || results[0].errors[i].e != results[2].errors[i].e;
  }
  EXPECT_TRUE(identical);
  EXPECT_TRUE(differs);
  EXPECT_EQ(results[0].trajectories, results[1].trajectories);
}

TEST(Errors, RefusesWhatItCannotFly) {
  Scenario bias = field_scenario();
  bias.navigation.bias_state = true;
  const PlanningSession session(bias);
  const std::vector<PathStep> steps =
      straight_steps(NavigationMode::kGps, GuidanceMode::kWaypoint, 1);
  EXPECT_FALSE(flight_from_steps(session, steps, "x").ok());

  // Wall following where there is no wall (the middle of the field, far from the building).
  std::vector<PathStep> open = {
      {NodeIndex{5, 2, 4}, NavigationMode::kGps, GuidanceMode::kWaypoint},
      {NodeIndex{10, 2, 4}, NavigationMode::kGps, GuidanceMode::kWallFollowing}};
  EXPECT_FALSE(flight_from_steps(field_session(), open, "x").ok());

  Result<Flight> flight = flight_from_steps(field_session(), steps, "x");
  ASSERT_TRUE(flight.ok());
  SimulationOptions none;
  none.runs = 0;
  EXPECT_FALSE(simulate_flight(field_session().context(), *flight, none).ok());
  std::atomic<bool> cancel{true};
  SimulationOptions cancelled;
  cancelled.cancel = &cancel;
  const auto interrupted = simulate_flight(field_session().context(), *flight, cancelled);
  ASSERT_FALSE(interrupted.ok());
  EXPECT_EQ(interrupted.error().code, ErrorCode::kBudgetExceeded);
}

}  // namespace
}  // namespace corridor
