// The statistics of the consistency and collision reports: chi-square bounds of the average NEES,
// the chi-square distribution function, and binomial confidence intervals.
//
// Average NEES. If the errors e_r of R runs are independent N(0, E) in d dimensions, each
// e_r^T E^-1 e_r is chi-square with d degrees of freedom, so R times their mean is chi-square
// with R d degrees of freedom: the mean has expectation d and, at confidence c, lies in
// [q((1-c)/2), q((1+c)/2)] / R, q the chi-square quantile of R d degrees of freedom, computed
// exactly (bisection of the regularized incomplete gamma function); the Wilson-Hilferty
// approximation (chi2_k / k)^(1/3) ~ N(1 - 2/(9k), 2/(9k)) brackets it and is exposed for
// comparison (relative error 2.5 % at k = 6 in the lower 2.5 % tail, below 1e-5 at k = 12000).
//
// Shares of runs (inside the 2-sigma ellipsoid, collisions) are binomial; their intervals are
// Wilson score intervals, which stay inside [0, 1] and behave at 0 and R successes.
#pragma once

#include <cstddef>

namespace corridor {

struct Interval {
  double low = 0.0;
  double high = 0.0;
  bool contains(double x) const { return low <= x && x <= high; }
};

// Inverse of the standard normal distribution function, for p in (0, 1); to about 1e-15
// (bisection on std::erfc).
double normal_quantile(double p);

// Regularized lower incomplete gamma function P(a, x), a > 0, x >= 0 (series for x < a + 1,
// continued fraction beyond; Numerical Recipes 6.2), to about 1e-14.
double regularized_gamma_p(double a, double x);

// P(chi2_k <= x).
double chi_square_cdf(double x, double dof);

// The p-quantile of chi2_k, exact to ~1e-13 relative; p in (0, 1), k > 0.
double chi_square_quantile(double p, double dof);
// The Wilson-Hilferty approximation of the same.
double wilson_hilferty_quantile(double p, double dof);

// The two-sided `confidence` interval of the mean NEES of `runs` independent consistent runs in
// `dimension` dimensions (see the file comment). runs >= 1.
Interval mean_nees_bounds(int dimension, std::size_t runs, double confidence = 0.95);

// The Wilson score interval of a share `successes / trials` at `confidence`; [0, 1] for 0 trials.
Interval wilson_interval(std::size_t successes, std::size_t trials, double confidence = 0.95);

// The Clopper-Pearson ("exact") interval of a binomial share at `confidence` (two-sided: each
// end leaves (1 - confidence) / 2 outside): the high end p solves P(Bin(n, p) <= k) =
// (1 - confidence) / 2, the low end P(Bin(n, p) >= k) = the same; 0 and 1 at k = 0 and k = n.
// Never narrower than the true coverage asks (unlike Wilson's): the bound a chance constraint
// is checked against (docs/risk.md). The binomial sums are formed in log space; bisection to
// 1e-15 absolute.
Interval clopper_pearson_interval(std::size_t successes, std::size_t trials,
                                  double confidence = 0.95);
// P(Bin(n, p) <= k).
double binomial_cdf(std::size_t k, std::size_t n, double p);

// "Inside the 2-sigma ellipsoid": a 3-D position error e_X with e_X^T E_X^-1 e_X <= 4, the set
// that docs/model.md section 6 inflates by the safety ellipsoid. Its probability under a consistent
// Gaussian is P(chi2_3 <= 4) = 0.7385.
inline constexpr double kTwoSigmaSquared = 4.0;
inline constexpr int kTwoSigmaDimension = 3;
double two_sigma_probability();

}  // namespace corridor
