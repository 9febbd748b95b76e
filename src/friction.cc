#include "tstune/friction.h"

#include <cmath>

namespace tstune {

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
    if (coulomb[i] != 0.0) out[i] += coulomb[i] * std::tanh(qd[i] / smoothing_velocity[i]);
  }
}

}  // namespace tstune
