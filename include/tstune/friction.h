// Joint friction F(q') = Fv q' + Fc tanh(q' / v_s), per joint (a project default: the
// paper names friction but gives no model).
#pragma once

#include <Eigen/Core>

namespace tstune {

struct Friction {
  Eigen::VectorXd viscous;              // Fv (n) [N m s/rad], >= 0
  Eigen::VectorXd coulomb;              // Fc (n) [N m], >= 0
  Eigen::VectorXd smoothing_velocity;   // v_s (n) [rad/s], > 0

  // The project default for n joints: Fv = 0.5, Fc = 0.2, v_s = 0.01.
  static Friction Default(int dof);
  static Friction None(int dof);

  // out (n) [N m] = F(qd).
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> out) const;
};

}  // namespace tstune
