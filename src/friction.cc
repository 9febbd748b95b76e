#include "tstune/friction.h"

#include <cmath>

namespace tstune {
namespace {

// tanh through one exp (libm's tanh costs three times as much); exact to rounding, and
// saturated where exp(2|x|) would overflow the difference.
inline double Tanh(double x) {
  const double m = std::abs(x);
  if (m > 20.0) return std::copysign(1.0, x);
  const double e = std::exp(-2.0 * m);
  return std::copysign((1.0 - e) / (1.0 + e), x);
}

}  // namespace

Friction Friction::Default(int dof) {
  return Friction{Eigen::VectorXd::Constant(dof, 0.5), Eigen::VectorXd::Constant(dof, 0.2),
                  Eigen::VectorXd::Constant(dof, 0.01)};
}

Friction Friction::None(int dof) {
  return Friction{Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof),
                  Eigen::VectorXd::Ones(dof)};
}

void Friction::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& qd,
                        Eigen::Ref<Eigen::VectorXd> out) const {
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    out[i] = viscous[i] * qd[i];
    if (coulomb[i] != 0.0) out[i] += coulomb[i] * Tanh(qd[i] / smoothing_velocity[i]);
  }
}

}  // namespace tstune
