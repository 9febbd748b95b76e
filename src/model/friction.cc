#include "tstune/model/friction.h"

namespace tstune {

Friction Friction::Default(int dof) {
  return Friction{Eigen::VectorXd::Constant(dof, 0.5), Eigen::VectorXd::Constant(dof, 0.2),
                  Eigen::VectorXd::Constant(dof, 0.01)};
}

Friction Friction::None(int dof) {
  return Friction{Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Ones(dof)};
}

}  // namespace tstune
