#include "tstune/model/arm_model.h"

namespace tstune {

double ArmModel::KineticEnergy(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               DynamicsTerms* terms) const {
  ComputeDynamics(q, qd, terms);
  return 0.5 * qd.dot(terms->mass * qd);
}

}  // namespace tstune
