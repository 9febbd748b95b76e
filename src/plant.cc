#include "tstune/plant.h"

namespace tstune {

PlantWorkspace::PlantWorkspace(int dof)
    : terms(dof),
      mass_factor(dof),
      friction(Eigen::VectorXd::Zero(dof)),
      disturbance(Eigen::VectorXd::Zero(dof)),
      effectiveness(Eigen::VectorXd::Ones(dof)),
      bias(Eigen::VectorXd::Zero(dof)),
      rhs(Eigen::VectorXd::Zero(dof)) {}

Plant::Plant(std::shared_ptr<const ArmModel> arm, Friction friction, Waveform disturbance,
             ActuatorFaults faults)
    : arm_(std::move(arm)),
      friction_(std::move(friction)),
      disturbance_(std::move(disturbance)),
      faults_(std::move(faults)) {}

void Plant::Prepare(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, PlantWorkspace* ws) const {
  arm_->ComputeDynamics(q, qd, &ws->terms);
  friction_.Evaluate(qd, ws->friction);
  disturbance_.Evaluate(t, ws->disturbance);
  faults_.Evaluate(t, ws->effectiveness, ws->bias);
}

void Plant::Acceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                         const Eigen::Ref<const Eigen::VectorXd>& tau, PlantWorkspace* ws,
                         Eigen::Ref<Eigen::VectorXd> qdd) const {
  Prepare(t, q, qd, ws);
  ws->rhs = ws->effectiveness.cwiseProduct(tau) + ws->bias - ws->terms.coriolis_times_qd -
            ws->terms.gravity - ws->friction - ws->disturbance;
  ws->mass_factor.compute(ws->terms.mass);
  qdd = ws->rhs;
  ws->mass_factor.solveInPlace(qdd);
}

bool Plant::TorqueForAcceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                                  const Eigen::Ref<const Eigen::VectorXd>& qdd, PlantWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> tau) const {
  Prepare(t, q, qd, ws);
  ws->rhs.noalias() = ws->terms.mass * qdd;
  ws->rhs += ws->terms.coriolis_times_qd + ws->terms.gravity + ws->friction + ws->disturbance -
             ws->bias;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (ws->effectiveness[i] <= 0.0) return false;
    tau[i] = ws->rhs[i] / ws->effectiveness[i];
  }
  return true;
}

}  // namespace tstune
