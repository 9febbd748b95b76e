#include "tstune/observer.h"

#include <cmath>

namespace tstune {

void DisturbanceObserver::AuxiliaryRate(const DynamicsTerms& nominal,
                                        const SmallCholesky& mass_factor,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau,
                                        const Eigen::Ref<const Eigen::VectorXd>& xe,
                                        Eigen::Ref<Eigen::VectorXd> xa_rate) const {
  xa_rate = tau - nominal.coriolis_times_qd - nominal.gravity + gains_.gamma1 * xe;
  mass_factor.SolveInPlace(xa_rate);
}

void DisturbanceObserver::EstimateRate(const Eigen::Ref<const Eigen::VectorXd>& xe_rate,
                                       const Eigen::Ref<const Eigen::VectorXd>& x_tilde,
                                       Eigen::Ref<Eigen::VectorXd> xe_hat_rate) const {
  const double r = x_tilde.norm();
  double coefficient = gains_.gamma2 * gains_.gamma3;
  if (r > 0.0) coefficient += gains_.gamma4 * std::pow(r, gains_.beta - 1.0);
  xe_hat_rate = xe_rate - coefficient * x_tilde;
}

void DisturbanceObserver::Estimate(const Eigen::Ref<const Eigen::MatrixXd>& mass,
                                   const Eigen::Ref<const Eigen::VectorXd>& xe_rate,
                                   const Eigen::Ref<const Eigen::VectorXd>& xe_hat,
                                   Eigen::Ref<Eigen::VectorXd> d_hat) const {
  d_hat.noalias() = mass.lazyProduct(xe_rate);
  d_hat += gains_.gamma1 * xe_hat;
}

}  // namespace tstune
