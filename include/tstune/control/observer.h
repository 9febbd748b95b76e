// The time-synchronized disturbance observer (docs/equations.md#lumped-disturbance-and-observer, paper eqs. 16-22),
// torque level.
//   xa'     = M^-1 (tau - C q' - G + gamma1 xe),      xe = q' - xa
//   xe_hat' = xe' - gamma2 gamma3 x~ - gamma4 sig^beta(x~),   x~ = xe_hat - xe
//   d_hat   = M xe' + gamma1 xe_hat
// so d_hat - d = gamma1 x~ and x~' = -gamma2 gamma3 x~ - gamma4 sig^beta(x~): finite time,
// all components arriving together. The observer is stateless: its state lives in the
// simulator, which steps xa and xe_hat by forward Euler in sampled mode, and in ideal mode
// (xe' exact) integrates x~ by its closed dynamics, since there d_hat = d + gamma1 x~.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "tstune/control/gains.h"
#include "tstune/model/arm_model.h"
#include "tstune/model/lane_math.h"

namespace tstune {

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const ObserverGains& gains) : gains_(gains) {}

  // xa_rate (n) [rad/s^2] from the nominal terms, their mass factor, the torque tau (n)
  // [N m] and xe (n) [rad/s].
  template <class Terms, class Factor, class Vec>
  void AuxiliaryRate(const Terms& nominal, const Factor& mass_factor, const Vec& tau, const Vec& xe,
                     Vec& xa_rate) const {
    xa_rate = tau - nominal.coriolis_times_qd - nominal.gravity + gains_.gamma1 * xe;
    mass_factor.SolveInPlace(xa_rate);
  }

  // The estimation error's own dynamics, x~' = -gamma2 gamma3 x~ - gamma4 sig^beta(x~)
  // (n) [rad/s^2], given x~ (n) [rad/s].
  template <class Vec>
  void ErrorRate(const Vec& x_tilde, Vec& x_tilde_rate) const {
    const double r2 = x_tilde.squaredNorm();  // ||x~||^(beta-1) from ||x~||^2: no square root
    double coefficient = gains_.gamma2 * gains_.gamma3;
    if (r2 > 0.0) coefficient += gains_.gamma4 * lane_math::Exp((0.5 * (gains_.beta - 1.0)) * lane_math::Log(r2));
    x_tilde_rate = -coefficient * x_tilde;
  }

  // xe_hat_rate (n) [rad/s^2] = xe' + x~' from xe' (n) and the estimation error x~ (n) [rad/s].
  template <class Vec>
  void EstimateRate(const Vec& xe_rate, const Vec& x_tilde, Vec& xe_hat_rate) const {
    ErrorRate(x_tilde, xe_hat_rate);
    xe_hat_rate += xe_rate;
  }

  // d_hat (n) [N m] = M xe' + gamma1 xe_hat.
  template <class Mat, class Vec, class VecIn>
  void Estimate(const Mat& mass, const Vec& xe_rate, const VecIn& xe_hat, Vec& d_hat) const {
    d_hat.noalias() = mass.lazyProduct(xe_rate);
    d_hat += gains_.gamma1 * xe_hat;
  }

  const ObserverGains& gains() const { return gains_; }

 private:
  ObserverGains gains_;
};

}  // namespace tstune
