// LDL^T factorisation and solve of a small symmetric positive definite matrix (the n x n
// joint-space mass matrix), in plain loops.
//
// Why not Eigen::LLT or LDLT: for dynamic-size matrices of a few joints their blocked
// routines are out-of-line calls whose set-up costs more than the arithmetic, and the
// simulator factors M at every RK4 stage. Why LDL^T rather than Cholesky: it needs no
// square roots, only one reciprocal per column. No pivoting: M is positive definite.
// Storage is allocated once, for n joints.
#pragma once

#include <Eigen/Core>

namespace tstune {

template <int N>
class SmallLdltT {
 public:
  explicit SmallLdltT(int n)
      : lower_(Eigen::Matrix<double, N, N>::Zero(n, n)),
        diagonal_(Eigen::Matrix<double, N, 1>::Zero(n)),
        inverse_diagonal_(Eigen::Matrix<double, N, 1>::Zero(n)) {}

  // Factors a = L D L^T (L unit lower triangular, D diagonal); returns false when a is not
  // positive definite (some pivot of D is not > 0). Reads the lower triangle of a.
  template <class Matrix>
  bool Compute(const Matrix& a) {
    const Eigen::Index n = a.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      double pivot = a(j, j);
      for (Eigen::Index k = 0; k < j; ++k) pivot -= lower_(j, k) * lower_(j, k) * diagonal_[k];
      if (!(pivot > 0.0)) return false;
      diagonal_[j] = pivot;
      inverse_diagonal_[j] = 1.0 / pivot;  // the one division of the column
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double sum = a(i, j);
        for (Eigen::Index k = 0; k < j; ++k) sum -= lower_(i, k) * lower_(j, k) * diagonal_[k];
        lower_(i, j) = sum * inverse_diagonal_[j];
      }
    }
    return true;
  }

  // b <- a^-1 b.
  template <class Vector>
  void SolveInPlace(Vector&& b) const {
    const Eigen::Index n = b.size();
    for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
      double sum = b[i];
      for (Eigen::Index k = 0; k < i; ++k) sum -= lower_(i, k) * b[k];
      b[i] = sum;
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T x = D^-1 y
      double sum = b[i] * inverse_diagonal_[i];
      for (Eigen::Index k = i + 1; k < n; ++k) sum -= lower_(k, i) * b[k];
      b[i] = sum;
    }
  }

 private:
  Eigen::Matrix<double, N, N> lower_;             // L below the diagonal (unit diagonal implied)
  Eigen::Matrix<double, N, 1> diagonal_;          // D
  Eigen::Matrix<double, N, 1> inverse_diagonal_;  // 1 / D
};
using SmallLdlt = SmallLdltT<Eigen::Dynamic>;

}  // namespace tstune
