// The time-synchronized disturbance observer (equations.md, paper eqs. 16-22), torque level.
//   xa'     = M^-1 (tau - C q' - G + gamma1 xe),      xe = q' - xa
//   xe_hat' = xe' - gamma2 gamma3 x~ - gamma4 sig^beta(x~),   x~ = xe_hat - xe
//   d_hat   = M xe' + gamma1 xe_hat
// so d_hat - d = gamma1 x~ and x~' = -gamma2 gamma3 x~ - gamma4 sig^beta(x~): finite time,
// all components arriving together. The observer is stateless: xa and xe_hat live in the
// simulator's state, which integrates them (ideal mode) or steps them (sampled mode).
#pragma once

#include <Eigen/Core>

#include "tstune/arm_model.h"
#include "tstune/small_cholesky.h"
#include "tstune/gains.h"

namespace tstune {

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const Gains& gains) : gains_(gains) {}

  // xa_rate (n) [rad/s^2] from the nominal terms, their mass factor, the torque tau (n)
  // [N m] and xe (n) [rad/s].
  void AuxiliaryRate(const DynamicsTerms& nominal, const SmallCholesky& mass_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& tau,
                     const Eigen::Ref<const Eigen::VectorXd>& xe,
                     Eigen::Ref<Eigen::VectorXd> xa_rate) const;

  // xe_hat_rate (n) [rad/s^2] from xe' (n) and the estimation error x~ (n) [rad/s].
  void EstimateRate(const Eigen::Ref<const Eigen::VectorXd>& xe_rate,
                    const Eigen::Ref<const Eigen::VectorXd>& x_tilde,
                    Eigen::Ref<Eigen::VectorXd> xe_hat_rate) const;

  // d_hat (n) [N m] = M xe' + gamma1 xe_hat.
  void Estimate(const Eigen::Ref<const Eigen::MatrixXd>& mass,
                const Eigen::Ref<const Eigen::VectorXd>& xe_rate,
                const Eigen::Ref<const Eigen::VectorXd>& xe_hat,
                Eigen::Ref<Eigen::VectorXd> d_hat) const;

  const Gains& gains() const { return gains_; }

 private:
  Gains gains_;
};

}  // namespace tstune
