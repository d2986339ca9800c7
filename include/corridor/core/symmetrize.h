// Symmetrizing a covariance: the filter's and the execution models' updates are symmetric in exact
// arithmetic; rounding leaves a skew part that would grow over thousands of sub-steps. Averaging
// each off-diagonal pair with its mirror removes it (docs/model.md sections 3 and 5).
#pragma once

#include <Eigen/Core>

namespace corridor {

// Averages the square matrix m with its transpose, from row and column `first` on (a leading
// block whose symmetry is known is left alone).
template <class Derived>
void symmetrize(Eigen::MatrixBase<Derived>& m, int first = 0) {
  const int n = int(m.rows());
  for (int r = first; r < n; ++r) {
    for (int c = r + 1; c < n; ++c) {
      const double mean = 0.5 * (m(r, c) + m(c, r));
      m(r, c) = mean;
      m(c, r) = mean;
    }
  }
}

}  // namespace corridor
