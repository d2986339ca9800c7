#include "corridor/simulation/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "corridor/simulation/random.h"

namespace corridor {
namespace {

// The chi-square quantile by bisection of the distribution function: the reference the
// Wilson-Hilferty approximation is held against.
double exact_quantile(double p, double dof) {
  double lo = 0.0;
  double hi = dof + 20.0 * std::sqrt(2.0 * dof) + 50.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Statistics, NormalQuantileMatchesTables) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167814, 1e-11);
  EXPECT_NEAR(normal_quantile(0.99995), 3.890591886413094, 1e-10);
}

TEST(Statistics, ChiSquareDistributionFunctionMatchesClosedForms) {
  // 2 degrees of freedom: 1 - exp(-x/2). 3: erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2).
  for (const double x : {0.1, 1.0, 4.0, 12.0, 40.0}) {
    EXPECT_NEAR(chi_square_cdf(x, 2.0), 1.0 - std::exp(-0.5 * x), 1e-13) << x;
    const double three =
        std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x);
    EXPECT_NEAR(chi_square_cdf(x, 3.0), three, 1e-13) << x;
  }
  // Printed tables: chi2_6 at 0.95 is 12.5916, chi2_100 at 0.975 is 129.561.
  EXPECT_NEAR(chi_square_cdf(12.5916, 6.0), 0.95, 2e-6);
  EXPECT_NEAR(chi_square_cdf(129.561, 100.0), 0.975, 2e-6);
  EXPECT_NEAR(two_sigma_probability(), 0.7385358700508894, 1e-12);
}

TEST(Statistics, ChiSquareQuantileMatchesTablesAndWilsonHilferty) {
  // Printed tables: chi2_6 at 0.025 and 0.975, chi2_3 at 0.95.
  EXPECT_NEAR(chi_square_quantile(0.025, 6.0), 1.2373, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.975, 6.0), 14.4494, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.95, 3.0), 7.8147, 1e-4);
  for (const double p : {0.0005, 0.025, 0.975, 0.9995}) {
    for (const double dof : {6.0, 600.0, 12000.0}) {
      EXPECT_NEAR(chi_square_quantile(p, dof) / exact_quantile(p, dof), 1.0, 1e-10) << p;
    }
    // Wilson-Hilferty: rough at 6 degrees of freedom, close at thousands.
    EXPECT_NEAR(wilson_hilferty_quantile(0.025, 6.0) / exact_quantile(0.025, 6.0), 1.0, 0.03);
    EXPECT_NEAR(wilson_hilferty_quantile(p, 12000.0) / exact_quantile(p, 12000.0), 1.0, 1e-5);
  }
}

TEST(Statistics, WilsonIntervalMatchesTextbookValues) {
  // Newcombe (1998), Table I: 0/10 -> [0, 0.2775]; 81/263 -> [0.2553, 0.3662] at 95 %.
  const Interval none = wilson_interval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 1e-4);
  const Interval some = wilson_interval(81, 263);
  EXPECT_NEAR(some.low, 0.2553, 1e-4);
  EXPECT_NEAR(some.high, 0.3662, 1e-4);
  const Interval all = wilson_interval(10, 10);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 1.0 - 0.2775, 1e-4);
}

// The bounds of the mean NEES are what they claim: over many independent batches of exactly
// consistent 6-D errors, about 95 % of the batch means fall inside (binomial tolerance).
TEST(Statistics, MeanNeesBoundsCoverConsistentErrors) {
  constexpr std::size_t kRuns = 50;
  constexpr int kBatches = 4000;
  const Interval bounds = mean_nees_bounds(6, kRuns, 0.95);
  EXPECT_LT(bounds.low, 6.0);
  EXPECT_GT(bounds.high, 6.0);
  RunRandom random(7, 0);
  int inside = 0;
  for (int b = 0; b < kBatches; ++b) {
    double sum = 0.0;
    for (std::size_t r = 0; r < kRuns; ++r) sum += random.normal6().squaredNorm();
    if (bounds.contains(sum / double(kRuns))) ++inside;
  }
  const double share = double(inside) / kBatches;
  EXPECT_NEAR(share, 0.95, 4.0 * std::sqrt(0.95 * 0.05 / kBatches));
}

TEST(Random, StreamsDependOnSeedAndRunOnly) {
  RunRandom a(1, 5), b(1, 5), c(1, 6), d(2, 5);
  const double first = a.normal();
  EXPECT_EQ(first, b.normal());
  EXPECT_NE(first, c.normal());
  EXPECT_NE(first, d.normal());
  EXPECT_NE(run_seed(1, 0), run_seed(0, 1));
  // splitmix64 reference value (Vigna's splitmix64.c from state 0: first output).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
}

TEST(Random, BoxMullerDrawsAreStandardNormal) {
  constexpr int kDraws = 400000;
  RunRandom random(3, 11);
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond_two = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = random.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    if (std::abs(x) > 2.0) ++beyond_two;
  }
  const double n = kDraws;
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  const double tail = std::erfc(2.0 / std::sqrt(2.0));  // P(|x| > 2) = 0.0455
  EXPECT_NEAR(beyond_two / n, tail, 5.0 * std::sqrt(tail * (1.0 - tail) / n));
}

}  // namespace
}  // namespace corridor
