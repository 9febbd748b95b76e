// The two fractional powers of the method (equations.md, "Notation").
//
//   sig^a(x)      = ||x||^a x / ||x||   (0 at x = 0): keeps the direction of x, so every
//                   component of a vector driven by it reaches zero at the same moment.
//   sign(x_i)|x_i|^a per element: the classical, element-wise power (the contrast law).
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace tstune {

// out = sig^a(x). x and out have the same length; they may alias.
inline void SigPower(const Eigen::Ref<const Eigen::VectorXd>& x, double a,
                     Eigen::Ref<Eigen::VectorXd> out) {
  const double norm = x.norm();
  if (norm == 0.0) {
    out.setZero();
    return;
  }
  out = (std::pow(norm, a - 1.0)) * x;
}

// out_i = sign(x_i) |x_i|^a. x and out may alias.
inline void ElementwiseSigPower(const Eigen::Ref<const Eigen::VectorXd>& x, double a,
                                Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double m = std::abs(x[i]);
    out[i] = m == 0.0 ? 0.0 : std::copysign(std::pow(m, a), x[i]);
  }
}

// The angle [rad] between two non-zero vectors, accurate near 0 and pi (no acos).
inline double AngleBetween(const Eigen::Ref<const Eigen::VectorXd>& a,
                           const Eigen::Ref<const Eigen::VectorXd>& b) {
  const double na = a.norm();
  const double nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 0.0;
  const double diff = (a / na - b / nb).norm();
  const double sum = (a / na + b / nb).norm();
  return 2.0 * std::atan2(diff, sum);
}

}  // namespace tstune
