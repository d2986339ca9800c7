#include "corridor/simulation/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace corridor {
namespace {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Series of P(a, x) for x < a + 1.
double gamma_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 10000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction of Q(a, x) = 1 - P(a, x) for x >= a + 1 (modified Lentz).
double gamma_continued_fraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // The distribution function is monotone: bisect it over [-40, 40] to the last bit.
  double lo = -40.0;
  double hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double regularized_gamma_p(double a, double x) {
  if (!(x > 0.0)) return 0.0;
  if (x < a + 1.0) return gamma_series(a, x);
  return 1.0 - gamma_continued_fraction(a, x);
}

double chi_square_cdf(double x, double dof) { return regularized_gamma_p(0.5 * dof, 0.5 * x); }

double wilson_hilferty_quantile(double p, double dof) {
  const double variance = 2.0 / (9.0 * dof);
  const double cube_root = 1.0 - variance + normal_quantile(p) * std::sqrt(variance);
  return cube_root > 0.0 ? dof * cube_root * cube_root * cube_root : 0.0;
}

double chi_square_quantile(double p, double dof) {
  if (!(p > 0.0)) return 0.0;
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // Bracket around Wilson-Hilferty, then bisect the distribution function.
  const double guess = wilson_hilferty_quantile(p, dof);
  double lo = 0.0;
  double hi = std::max(2.0 * guess, dof + 10.0 * std::sqrt(2.0 * dof) + 10.0);
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval mean_nees_bounds(int dimension, std::size_t runs, double confidence) {
  const double dof = double(dimension) * double(runs);
  const double tail = 0.5 * (1.0 - confidence);
  return {chi_square_quantile(tail, dof) / double(runs),
          chi_square_quantile(1.0 - tail, dof) / double(runs)};
}

Interval wilson_interval(std::size_t successes, std::size_t trials, double confidence) {
  if (trials == 0) return {0.0, 1.0};
  const double n = double(trials);
  const double share = double(successes) / n;
  const double z = normal_quantile(0.5 * (1.0 + confidence));
  const double z2 = z * z;
  const double centre = (share + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half =
      z * std::sqrt(share * (1.0 - share) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  // At 0 or R successes one end is exactly 0 or 1; clamp the rounding.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

double binomial_cdf(std::size_t k, std::size_t n, double p) {
  if (k >= n || p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  const double log_p = std::log(p), log_q = std::log1p(-p);
  const double nn = double(n);
  // Terms in log space, summed from the largest down so that nothing underflows early.
  double largest = -std::numeric_limits<double>::infinity();
  std::vector<double> terms(k + 1);
  for (std::size_t i = 0; i <= k; ++i) {
    const double ii = double(i);
    terms[i] = std::lgamma(nn + 1.0) - std::lgamma(ii + 1.0) - std::lgamma(nn - ii + 1.0) +
               ii * log_p + (nn - ii) * log_q;
    largest = std::max(largest, terms[i]);
  }
  double sum = 0.0;
  for (const double t : terms) sum += std::exp(t - largest);
  return std::min(1.0, std::exp(largest) * sum);
}

Interval clopper_pearson_interval(std::size_t successes, std::size_t trials, double confidence) {
  if (trials == 0) return {0.0, 1.0};
  const double tail = 0.5 * (1.0 - confidence);
  const std::size_t k = std::min(successes, trials);
  // P(Bin <= k) falls as p grows: bisection for the p where it crosses the tail.
  const auto solve = [&](std::size_t at_most, double target) {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (binomial_cdf(at_most, trials, mid) > target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  Interval interval;
  interval.high = k == trials ? 1.0 : solve(k, tail);
  // P(Bin >= k) = tail  <=>  P(Bin <= k - 1) = 1 - tail.
  interval.low = k == 0 ? 0.0 : solve(k - 1, 1.0 - tail);
  return interval;
}

double two_sigma_probability() {
  return chi_square_cdf(kTwoSigmaSquared, double(kTwoSigmaDimension));
}

}  // namespace corridor
