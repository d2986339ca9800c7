// The chance constraint's pieces (issue 17, docs/model.md section 8b): the chi-square tail
// against the library's own chi-square distribution function, the deviation bound, the
// Clopper-Pearson interval against closed forms, and the risk-bounded search's answer to
// a limit no route can meet.
#include "corridor/search/risk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/scenarios.h"
#include "corridor/io/plan_io.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/statistics.h"

namespace corridor {
namespace {

TEST(Risk, ChiSquareTailIsOneMinusTheDistributionFunction) {
  for (const double x : {0.1, 1.0, 4.0, 7.81, 16.0, 30.0}) {
    EXPECT_NEAR(chi_square3_tail(x), 1.0 - chi_square_cdf(x, 3.0), 1e-12) << x;
  }
  EXPECT_EQ(chi_square3_tail(0.0), 1.0);
  EXPECT_EQ(chi_square3_tail(-1.0), 1.0);
}

TEST(Risk, DeviationBoundUsesTheLargestAxis) {
  const Mat3 E = Vec3(1.0, 4.0, 0.25).asDiagonal();  // sigma_max = 2 m
  // P(|e| >= 6) <= Q_3(36 / 4) = Q_3(9).
  EXPECT_NEAR(deviation_probability_bound(E, 6.0), 1.0 - chi_square_cdf(9.0, 3.0), 1e-12);
  EXPECT_EQ(deviation_probability_bound(E, 0.0), 1.0);
  EXPECT_EQ(deviation_probability_bound(Mat3::Zero(), 1.0), 0.0);
}

TEST(Risk, ClopperPearsonMatchesClosedForms) {
  // k = 0: the high end is 1 - (alpha / 2)^(1 / n).
  const Interval zero = clopper_pearson_interval(0, 10000);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, 1.0 - std::pow(0.025, 1.0 / 10000.0), 1e-12);
  // k = n: the low end is (alpha / 2)^(1 / n).
  const Interval all = clopper_pearson_interval(20, 20);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, std::pow(0.025, 1.0 / 20.0), 1e-12);
  // n = 1, k = 0 and 1 (the binomial is Bernoulli): high 0.975, low 0.025.
  EXPECT_NEAR(clopper_pearson_interval(0, 1).high, 0.975, 1e-12);
  EXPECT_NEAR(clopper_pearson_interval(1, 1).low, 0.025, 1e-12);
  const Interval cp = clopper_pearson_interval(5, 2000);
  EXPECT_LT(cp.low, 5.0 / 2000.0);
  EXPECT_GT(cp.high, 5.0 / 2000.0);
  // The high end is where P(Bin(n, p) <= k) is alpha / 2.
  EXPECT_NEAR(binomial_cdf(5, 2000, cp.high), 0.025, 1e-9);
  EXPECT_NEAR(binomial_cdf(1, 2, 0.5), 0.75, 1e-15);
}

TEST(Risk, ALimitTheBoundCannotMeetIsNoPath) {
  Scenario s = testing::empty_scenario({21, 21, 6}, Vec3(2, 2, 3));
  s.start = Vec3(20, 2, 12);
  s.goal = Vec3(20, 38, 12);
  const PlanningSession session(std::move(s));
  PlannerOptions bounded;
  bounded.modes = *parse_mode_set("TEST1");
  bounded.risk = 1e-12;
  const Plan p = session.plan(bounded);
  EXPECT_EQ(p.status, PlanStatus::kNoPath);
  EXPECT_NE(p.message.find("risk limit"), std::string::npos) << p.message;
}

}  // namespace
}  // namespace corridor
