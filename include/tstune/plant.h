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
#include "tstune/small_cholesky.h"
#include "tstune/friction.h"
#include "tstune/waveform.h"

namespace tstune {

// Scratch memory for Plant calls, allocated once for n joints.
struct PlantWorkspace {
  explicit PlantWorkspace(int dof);
  DynamicsTerms terms;
  SmallCholesky mass_factor;
  Eigen::VectorXd friction, disturbance, effectiveness, bias, rhs;  // (n) each
  // disturbance, effectiveness and bias depend on time alone: RK4 asks for each time
  // twice in a row, so they are kept for the last time evaluated.
  double signal_time = std::numeric_limits<double>::quiet_NaN();
};

class Plant {
 public:
  Plant(std::shared_ptr<const ArmModel> arm, Friction friction, Waveform disturbance,
        ActuatorFaults faults);

  int dof() const { return arm_->dof(); }
  const ArmModel& arm() const { return *arm_; }
  const ActuatorFaults& faults() const { return faults_; }

  // Forward dynamics: qdd (n) [rad/s^2] under commanded torque tau (n) [N m] at time t [s].
  void Acceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Eigen::Ref<const Eigen::VectorXd>& tau, PlantWorkspace* ws,
                    Eigen::Ref<Eigen::VectorXd> qdd) const;

  // As above, with M, C q', G already known at (q, qd) (a plant equal to the nominal model).
  bool TorqueForAcceleration(double t, const DynamicsTerms& known_terms,
                             const Eigen::Ref<const Eigen::VectorXd>& qd,
                             const Eigen::Ref<const Eigen::VectorXd>& qdd, PlantWorkspace* ws,
                             Eigen::Ref<Eigen::VectorXd> tau) const;

  // Inverse dynamics through the faults: the commanded torque tau (n) [N m] that makes the
  // plant accelerate at qdd. Returns false when a faulty actuator has no effectiveness left.
  bool TorqueForAcceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& qd,
                             const Eigen::Ref<const Eigen::VectorXd>& qdd, PlantWorkspace* ws,
                             Eigen::Ref<Eigen::VectorXd> tau) const;

 private:
  // Fills ws->friction, disturbance, effectiveness, bias at (t, qd).
  void PrepareForces(double t, const Eigen::Ref<const Eigen::VectorXd>& qd, PlantWorkspace* ws) const;
  // tau from the plant terms, given the forces prepared.
  bool SolveTorque(const DynamicsTerms& terms, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                   PlantWorkspace* ws, Eigen::Ref<Eigen::VectorXd> tau) const;

  std::shared_ptr<const ArmModel> arm_;
  Friction friction_;
  Waveform disturbance_;
  ActuatorFaults faults_;
};

}  // namespace tstune
