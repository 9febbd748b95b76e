// Joint friction F(q') = Fv q' + Fc tanh(q' / v_s), per joint (a project default: the
// paper names friction but gives no model).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "tstune/model/lane_math.h"

namespace tstune {

struct Friction {
  Eigen::VectorXd viscous;             // Fv (n) [N m s/rad], >= 0
  Eigen::VectorXd coulomb;             // Fc (n) [N m], >= 0
  Eigen::VectorXd smoothing_velocity;  // v_s (n) [rad/s], > 0

  // The project default for n joints: Fv = 0.5, Fc = 0.2, v_s = 0.01.
  static Friction Default(int dof);
  static Friction None(int dof);

  // out (n) [N m] = F(qd) for joint rates qd (n) [rad/s]. Inline: the plant calls it at
  // every RK4 stage with fixed-size vectors.
  template <class VecIn, class VecOut>
  void Evaluate(const VecIn& qd, VecOut&& out) const {
    for (Eigen::Index i = 0; i < qd.size(); ++i) {
      out[i] = viscous[i] * qd[i];
      if (coulomb[i] != 0.0) out[i] += coulomb[i] * Tanh(qd[i] / smoothing_velocity[i]);
    }
  }

  // tanh through one exp (libm's tanh costs three times as much); exact to rounding, and
  // saturated where exp(-2|x|) no longer changes 1.
  static double Tanh(double x) {
    const double m = std::abs(x);
    if (m > 20.0) return std::copysign(1.0, x);
    const double e = lane_math::Exp(-2.0 * m);
    return std::copysign((1.0 - e) / (1.0 + e), x);
  }
};

}  // namespace tstune
