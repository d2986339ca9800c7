// Symmetrizing a covariance: the filter's and the execution models' updates are symmetric in exact
// arithmetic; rounding leaves a skew part that would grow over thousands of sub-steps. Averaging
// each off-diagonal pair with its mirror removes it (docs/model.md sections 3 and 5).
// Rounding can also leave a covariance slightly indefinite where its true value is nearly
// singular; `nearest_psd` repairs that where a caller knows it can happen.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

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

// Replaces the symmetric matrix m, when (and only when) it is not positive semi-definite, by its
// nearest positive semi-definite matrix in the Frobenius norm: negative eigenvalues set to zero.
// Returns whether m was changed. A positive definite m costs one Cholesky factorization; a
// non-finite m is left for the caller to see.
template <class Scalar, int Rows, int Options, int MaxRows, int MaxCols>
bool nearest_psd(Eigen::Matrix<Scalar, Rows, Rows, Options, MaxRows, MaxCols>& m) {
  using Matrix = Eigen::Matrix<Scalar, Rows, Rows, Options, MaxRows, MaxCols>;
  if (Eigen::LLT<Matrix>(m).info() == Eigen::Success) return false;
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(m);
  if (eigen.info() != Eigen::Success) return false;
  if (eigen.eigenvalues().minCoeff() >= 0.0) return false;
  const typename Eigen::SelfAdjointEigenSolver<Matrix>::RealVectorType clamped =
      eigen.eigenvalues().cwiseMax(0.0);
  Matrix psd = eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  symmetrize(psd);
  m = psd;
  return true;
}

}  // namespace corridor
