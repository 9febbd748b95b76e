// Cholesky factorisation and solve of a small symmetric positive definite matrix (the
// n x n joint-space mass matrix), in plain loops.
//
// Why not Eigen::LLT: for dynamic-size matrices of a few joints its blocked routines are
// out-of-line calls whose set-up costs more than the arithmetic; the simulator factors M
// at every RK4 stage. Storage is allocated once, for n joints.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace tstune {

template <int N>
class SmallCholeskyT {
 public:
  explicit SmallCholeskyT(int n)
      : lower_(Eigen::Matrix<double, N, N>::Zero(n, n)), inverse_diagonal_(Eigen::Matrix<double, N, 1>::Zero(n)) {}

  // Factors a = L L^T; returns false when a is not positive definite.
  template <class Matrix>
  bool Compute(const Matrix& a) {
    const Eigen::Index n = a.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      double diagonal = a(j, j);
      for (Eigen::Index k = 0; k < j; ++k) diagonal -= lower_(j, k) * lower_(j, k);
      if (!(diagonal > 0.0)) return false;
      const double ljj = std::sqrt(diagonal);
      lower_(j, j) = ljj;
      inverse_diagonal_[j] = 1.0 / ljj;  // one division here, multiplications in every solve
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double sum = a(i, j);
        for (Eigen::Index k = 0; k < j; ++k) sum -= lower_(i, k) * lower_(j, k);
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
      b[i] = sum * inverse_diagonal_[i];
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T x = y
      double sum = b[i];
      for (Eigen::Index k = i + 1; k < n; ++k) sum -= lower_(k, i) * b[k];
      b[i] = sum * inverse_diagonal_[i];
    }
  }

 private:
  Eigen::Matrix<double, N, N> lower_;
  Eigen::Matrix<double, N, 1> inverse_diagonal_;
};
using SmallCholesky = SmallCholeskyT<Eigen::Dynamic>;

}  // namespace tstune
