// The true arm that the controller drives (docs/equations.md#plant):
//   M_p(q) q'' + C_p(q, q') q' + G_p(q) + F(q') + tau_d(t) = Omega(t) tau + Delta(t)
// M_p, C_p, G_p come from the plant's ArmModel, which a scenario may perturb away from the
// controller's nominal one.
#pragma once

#include <limits>
#include <memory>

#include <Eigen/Core>

#include "sim/small_ldlt.h"
#include "sim/waveform_sampler.h"
#include "tstune/model/actuator_faults.h"
#include "tstune/model/arm_model.h"
#include "tstune/model/friction.h"
#include "tstune/sim/waveform.h"

namespace tstune {

template <int N>
struct PlantWorkspaceT;

class Plant {
 public:
  Plant(std::shared_ptr<const ArmModel> arm, Friction friction, Waveform disturbance, ActuatorFaults faults)
      : arm_(std::move(arm)),
        friction_(std::move(friction)),
        disturbance_(std::move(disturbance)),
        faults_(std::move(faults)) {}

  int dof() const { return arm_->dof(); }
  const ArmModel& arm() const { return *arm_; }
  const ActuatorFaults& faults() const { return faults_; }
  const Waveform& disturbance() const { return disturbance_; }

  // Forward dynamics: qdd (n) [rad/s^2] under commanded torque tau (n) [N m] at time t [s].
  template <int N, class VecIn, class VecTau, class Out>
  void Acceleration(double t, const VecIn& q, const VecIn& qd, const VecTau& tau, PlantWorkspaceT<N>* ws,
                    Out&& qdd) const {
    arm_->ComputeDynamics(q, qd, &ws->terms);
    PrepareForces(t, qd, ws);
    ws->rhs = ws->effectiveness.cwiseProduct(tau) + ws->bias - ws->terms.coriolis_times_qd - ws->terms.gravity -
              ws->friction - ws->disturbance;
    qdd = ws->rhs;
    // A mass matrix that is not positive definite (a non-finite state): a NaN acceleration,
    // which the simulator reports as a status, instead of a solve with a stale factor.
    if (!ws->mass_factor.Compute(ws->terms.mass))
      qdd.setConstant(std::numeric_limits<double>::quiet_NaN());
    else
      ws->mass_factor.SolveInPlace(qdd);
  }

  // Inverse dynamics through the faults: the commanded torque tau (n) [N m] that makes the
  // plant accelerate at qdd. Returns false when a faulty actuator has no effectiveness left.
  template <int N, class VecIn, class Vec>
  bool TorqueForAcceleration(double t, const VecIn& q, const VecIn& qd, const Vec& qdd, PlantWorkspaceT<N>* ws,
                             Vec& tau) const {
    arm_->ComputeDynamics(q, qd, &ws->terms);
    return TorqueForAcceleration(t, ws->terms, qd, qdd, ws, tau);
  }

  // As above, with M, C q', G already known at (q, qd) (a plant equal to the nominal model).
  template <int N, class VecIn, class Vec>
  bool TorqueForAcceleration(double t, const DynamicsTermsT<N>& terms, const VecIn& qd, const Vec& qdd,
                             PlantWorkspaceT<N>* ws, Vec& tau) const {
    if (!ActuatorsEffective(t, ws)) return false;
    PrepareForces(t, qd, ws);
    ws->rhs.noalias() = terms.mass.lazyProduct(qdd);
    ws->rhs += terms.coriolis_times_qd + terms.gravity + ws->friction + ws->disturbance - ws->bias;
    tau = ws->rhs.cwiseQuotient(ws->effectiveness);
    return true;
  }

  // Whether every actuator keeps some effectiveness at time t [s] (fills ws->effectiveness
  // and ws->bias): without it no torque reaches the joint.
  template <int N>
  bool ActuatorsEffective(double t, PlantWorkspaceT<N>* ws) const {
    UpdateFaults(t, ws);
    return (ws->effectiveness.array() > 0.0).all();
  }

 private:
  // Fills ws->effectiveness and ws->bias for time t, unless they hold for it already.
  template <int N>
  void UpdateFaults(double t, PlantWorkspaceT<N>* ws) const {
    if (t == ws->fault_time) return;
    if (!faults_.SameLevels(t, ws->fault_time)) faults_.Evaluate(t, ws->effectiveness, ws->bias);
    ws->fault_time = t;
  }

  // Fills ws->friction, and (when t is new) disturbance, effectiveness, bias.
  template <int N, class VecIn>
  void PrepareForces(double t, const VecIn& qd, PlantWorkspaceT<N>* ws) const {
    friction_.Evaluate(qd, ws->friction);
    if (t != ws->disturbance_time) {
      ws->disturbance_signal.Evaluate(t, ws->disturbance);
      ws->disturbance_time = t;
    }
    UpdateFaults(t, ws);
  }

  std::shared_ptr<const ArmModel> arm_;
  Friction friction_;
  Waveform disturbance_;
  ActuatorFaults faults_;
};

// Scratch memory for the calls on one Plant, allocated once for its n joints (N:
// compile-time size or Eigen::Dynamic). signal_spacing [s]: the time grid the disturbance
// is fastest on (see WaveformSampler; 0: none, every time exact).
template <int N>
struct PlantWorkspaceT {
  using Vec = Eigen::Matrix<double, N, 1>;
  explicit PlantWorkspaceT(const Plant& plant, double signal_spacing = 0.0)
      : disturbance_signal(plant.disturbance(), signal_spacing),
        terms(plant.dof()),
        mass_factor(plant.dof()),
        friction(Vec::Zero(plant.dof())),
        disturbance(Vec::Zero(plant.dof())),
        effectiveness(Vec::Ones(plant.dof())),
        bias(Vec::Zero(plant.dof())),
        rhs(Vec::Zero(plant.dof())) {}
  WaveformSampler disturbance_signal;
  DynamicsTermsT<N> terms;
  SmallLdltT<N> mass_factor;
  Vec friction, disturbance, effectiveness, bias, rhs;  // (n) each
  // disturbance, effectiveness and bias depend on time alone: RK4 asks for each time
  // twice in a row, so they are kept for the last time evaluated (one time for each,
  // since the faults are also asked for alone).
  double disturbance_time = std::numeric_limits<double>::quiet_NaN();
  double fault_time = std::numeric_limits<double>::quiet_NaN();
};

using PlantWorkspace = PlantWorkspaceT<Eigen::Dynamic>;

}  // namespace tstune
