// The two fractional powers of the method (docs/equations.md#notation).
//
//   sig^a(x)      = ||x||^a x / ||x||   (0 at x = 0): keeps the direction of x, so every
//                   component of a vector driven by it reaches zero at the same moment.
//   sign(x_i)|x_i|^a per element: the classical, element-wise power (the contrast law).
//
// Both are a scale times x: sig^a(x) = ||x||^(a-1) x and sign(x_i)|x_i|^a = |x_i|^(a-1) x_i.
// The scales are the primitives the controller (controller.h) is built from, so that the
// tests of this header test the arithmetic the control law runs. The vector functions are
// templates on the Eigen type: fixed-size vectors stay fixed-size, nothing is allocated.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "tstune/model/lane_math.h"

namespace tstune {

// log ||x|| from r2 = ||x||^2 > 0: no square root, and one logarithm serves every power of
// the same vector.
inline double LogNorm(double r2) { return 0.5 * lane_math::Log(r2); }

// The scale of sig^a: ||x||^(a-1) from log_norm = LogNorm(||x||^2) (x != 0). One exp: two
// of them and one log are cheaper than two pows.
inline double SigPowerScale(double log_norm, double a) { return lane_math::Exp((a - 1.0) * log_norm); }

// The scale of the element-wise power: |x_i|^(a-1) from m = |x_i| > 0.
inline double ElementwisePowerScale(double m, double a) { return lane_math::PowPositive(m, a - 1.0); }

// out = sig^a(x). x and out have the same length; they may alias.
template <class In, class Out>
void SigPower(const Eigen::MatrixBase<In>& x, double a, Out&& out) {
  const double r2 = x.squaredNorm();
  if (r2 == 0.0) {
    out.setZero();
    return;
  }
  out = SigPowerScale(LogNorm(r2), a) * x;
}

// out_i = sign(x_i) |x_i|^a. x and out may alias.
template <class In, class Out>
void ElementwiseSigPower(const Eigen::MatrixBase<In>& x, double a, Out&& out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double m = std::abs(x[i]);
    out[i] = m == 0.0 ? 0.0 : ElementwisePowerScale(m, a) * x[i];
  }
}

// The angle [rad] between two vectors, accurate near 0 and pi (no acos); 0 when either is 0.
template <class A, class B>
double AngleBetween(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const double na = a.norm();
  const double nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 0.0;
  const double diff = (a / na - b / nb).norm();
  const double sum = (a / na + b / nb).norm();
  return 2.0 * std::atan2(diff, sum);
}

}  // namespace tstune
