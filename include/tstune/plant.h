// The true arm that the controller drives (equations.md, "Plant"):
//   M_p(q) q'' + C_p(q, q') q' + G_p(q) + F(q') + tau_d(t) = Omega(t) tau + Delta(t)
// M_p, C_p, G_p come from the plant's ArmModel, which a scenario may perturb away from the
// controller's nominal one.
#pragma once

#include <limits>
#include <memory>

#include <Eigen/Core>

#include "tstune/actuator_faults.h"
#include "tstune/arm_model.h"
#include "tstune/friction.h"
#include "tstune/small_cholesky.h"
#include "tstune/waveform.h"

namespace tstune {

// Scratch memory for Plant calls, allocated once for n joints (N: compile-time size or
// Eigen::Dynamic).
template <int N>
struct PlantWorkspaceT {
  using Vec = Eigen::Matrix<double, N, 1>;
  explicit PlantWorkspaceT(int dof)
      : terms(dof),
        mass_factor(dof),
        friction(Vec::Zero(dof)),
        disturbance(Vec::Zero(dof)),
        effectiveness(Vec::Ones(dof)),
        bias(Vec::Zero(dof)),
        rhs(Vec::Zero(dof)) {}
  DynamicsTermsT<N> terms;
  SmallCholeskyT<N> mass_factor;
  Vec friction, disturbance, effectiveness, bias, rhs;  // (n) each
  // disturbance, effectiveness and bias depend on time alone: RK4 asks for each time
  // twice in a row, so they are kept for the last time evaluated.
  double signal_time = std::numeric_limits<double>::quiet_NaN();
};
using PlantWorkspace = PlantWorkspaceT<Eigen::Dynamic>;

class Plant {
 public:
  Plant(std::shared_ptr<const ArmModel> arm, Friction friction, Waveform disturbance,
        ActuatorFaults faults)
      : arm_(std::move(arm)),
        friction_(std::move(friction)),
        disturbance_(std::move(disturbance)),
        faults_(std::move(faults)) {}

  int dof() const { return arm_->dof(); }
  const ArmModel& arm() const { return *arm_; }
  const ActuatorFaults& faults() const { return faults_; }

  // Forward dynamics: qdd (n) [rad/s^2] under commanded torque tau (n) [N m] at time t [s].
  template <int N, class VecIn, class VecTau, class Out>
  void Acceleration(double t, const VecIn& q, const VecIn& qd, const VecTau& tau,
                    PlantWorkspaceT<N>* ws, Out&& qdd) const {
    arm_->ComputeDynamics(q, qd, &ws->terms);
    PrepareForces(t, qd, ws);
    ws->rhs = ws->effectiveness.cwiseProduct(tau) + ws->bias - ws->terms.coriolis_times_qd -
              ws->terms.gravity - ws->friction - ws->disturbance;
    ws->mass_factor.Compute(ws->terms.mass);
    qdd = ws->rhs;
    ws->mass_factor.SolveInPlace(qdd);
  }

  // Inverse dynamics through the faults: the commanded torque tau (n) [N m] that makes the
  // plant accelerate at qdd. Returns false when a faulty actuator has no effectiveness left.
  template <int N, class VecIn, class Vec>
  bool TorqueForAcceleration(double t, const VecIn& q, const VecIn& qd, const Vec& qdd,
                             PlantWorkspaceT<N>* ws, Vec& tau) const {
    arm_->ComputeDynamics(q, qd, &ws->terms);
    return TorqueForAcceleration(t, ws->terms, qd, qdd, ws, tau);
  }

  // As above, with M, C q', G already known at (q, qd) (a plant equal to the nominal model).
  template <int N, class VecIn, class Vec>
  bool TorqueForAcceleration(double t, const DynamicsTermsT<N>& terms, const VecIn& qd,
                             const Vec& qdd, PlantWorkspaceT<N>* ws, Vec& tau) const {
    PrepareForces(t, qd, ws);
    ws->rhs.noalias() = terms.mass.lazyProduct(qdd);
    ws->rhs += terms.coriolis_times_qd + terms.gravity + ws->friction + ws->disturbance - ws->bias;
    for (Eigen::Index i = 0; i < tau.size(); ++i) {
      if (ws->effectiveness[i] <= 0.0) return false;
      tau[i] = ws->rhs[i] / ws->effectiveness[i];
    }
    return true;
  }

 private:
  // Fills ws->friction, and (when t is new) disturbance, effectiveness, bias.
  template <int N, class VecIn>
  void PrepareForces(double t, const VecIn& qd, PlantWorkspaceT<N>* ws) const {
    friction_.Evaluate(qd, ws->friction);
    if (t != ws->signal_time) {
      disturbance_.Evaluate(t, ws->disturbance);
      faults_.Evaluate(t, ws->effectiveness, ws->bias);
      ws->signal_time = t;
    }
  }

  std::shared_ptr<const ArmModel> arm_;
  Friction friction_;
  Waveform disturbance_;
  ActuatorFaults faults_;
};

}  // namespace tstune
