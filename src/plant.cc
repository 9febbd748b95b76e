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

void Plant::PrepareForces(double t, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          PlantWorkspace* ws) const {
  friction_.Evaluate(qd, ws->friction);
  if (t != ws->signal_time) {
    disturbance_.Evaluate(t, ws->disturbance);
    faults_.Evaluate(t, ws->effectiveness, ws->bias);
    ws->signal_time = t;
  }
}

void Plant::Acceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                         const Eigen::Ref<const Eigen::VectorXd>& tau, PlantWorkspace* ws,
                         Eigen::Ref<Eigen::VectorXd> qdd) const {
  arm_->ComputeDynamics(q, qd, &ws->terms);
  PrepareForces(t, qd, ws);
  ws->rhs = ws->effectiveness.cwiseProduct(tau) + ws->bias - ws->terms.coriolis_times_qd -
            ws->terms.gravity - ws->friction - ws->disturbance;
  ws->mass_factor.Compute(ws->terms.mass);
  qdd = ws->rhs;
  ws->mass_factor.SolveInPlace(qdd);
}

bool Plant::SolveTorque(const DynamicsTerms& terms, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                        PlantWorkspace* ws, Eigen::Ref<Eigen::VectorXd> tau) const {
  ws->rhs.noalias() = terms.mass.lazyProduct(qdd);
  ws->rhs += terms.coriolis_times_qd + terms.gravity + ws->friction + ws->disturbance - ws->bias;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (ws->effectiveness[i] <= 0.0) return false;
    tau[i] = ws->rhs[i] / ws->effectiveness[i];
  }
  return true;
}

bool Plant::TorqueForAcceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                                  const Eigen::Ref<const Eigen::VectorXd>& qdd, PlantWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> tau) const {
  arm_->ComputeDynamics(q, qd, &ws->terms);
  PrepareForces(t, qd, ws);
  return SolveTorque(ws->terms, qdd, ws, tau);
}

bool Plant::TorqueForAcceleration(double t, const DynamicsTerms& known_terms,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                                  const Eigen::Ref<const Eigen::VectorXd>& qdd, PlantWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> tau) const {
  PrepareForces(t, qd, ws);
  return SolveTorque(known_terms, qdd, ws, tau);
}

}  // namespace tstune
