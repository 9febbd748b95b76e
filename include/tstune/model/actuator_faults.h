// Actuator gain and bias faults (docs/equations.md#plant):
//   tau_c = Omega(t) tau + Delta(t),  Omega = I + diag(f_i)(Omega_f - I),  Delta = diag(f_i) Delta_f
//   f_i(t) = 0 before the onset Tf_i, 1 - exp(-a_i (t - Tf_i)) after (a_i = infinity: abrupt).
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace tstune {

struct ActuatorFault {
  int joint = 0;               // 0-based joint index (the config writes it 1-based, as the paper)
  double onset = 0.0;          // Tf_i [s]
  double effectiveness = 1.0;  // diagonal entry of Omega_f, in [0, 1]: 0.15 = 85 % lost
  double bias = 0.0;           // Delta_f entry [N m]
  double rate = std::numeric_limits<double>::infinity();  // a_i [1/s]; infinity = abrupt
};

class ActuatorFaults {
 public:
  ActuatorFaults() = default;
  explicit ActuatorFaults(std::vector<ActuatorFault> faults) : faults_(std::move(faults)) {}

  const std::vector<ActuatorFault>& faults() const { return faults_; }
  // Earliest onset [s], +infinity without faults.
  double FirstOnset() const;
  // Whether Omega and Delta are the same at times a and b [s]: no onset of an abrupt fault
  // between them, and no incipient fault begun at either (lets callers skip re-evaluation).
  bool SameLevels(double a, double b) const;
  // The diagonal of Omega(t) (n) and Delta(t) (n) [N m] at time t [s].
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> effectiveness, Eigen::Ref<Eigen::VectorXd> bias) const;

 private:
  std::vector<ActuatorFault> faults_;
};

}  // namespace tstune
