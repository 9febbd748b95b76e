#include "tstune/arm_model.h"

namespace tstune {

DynamicsTerms::DynamicsTerms(int dof)
    : mass(Eigen::MatrixXd::Zero(dof, dof)),
      coriolis(Eigen::MatrixXd::Zero(dof, dof)),
      coriolis_times_qd(Eigen::VectorXd::Zero(dof)),
      gravity(Eigen::VectorXd::Zero(dof)) {}

double ArmModel::KineticEnergy(const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               DynamicsTerms* terms) const {
  ComputeDynamics(q, qd, terms);
  return 0.5 * qd.dot(terms->mass * qd);
}

}  // namespace tstune
