#include "tstune/model/actuator_faults.h"

#include <algorithm>
#include <cmath>

namespace tstune {

double ActuatorFaults::FirstOnset() const {
  double first = std::numeric_limits<double>::infinity();
  for (const ActuatorFault& f : faults_) first = std::min(first, f.onset);
  return first;
}

bool ActuatorFaults::SameLevels(double a, double b) const {
  if (a == b) return true;
  for (const ActuatorFault& f : faults_) {
    const bool began_a = a >= f.onset, began_b = b >= f.onset;
    if (std::isnan(a) || std::isnan(b) || began_a != began_b) return false;
    if (began_a && !std::isinf(f.rate)) return false;  // still growing
  }
  return true;
}

void ActuatorFaults::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> effectiveness,
                              Eigen::Ref<Eigen::VectorXd> bias) const {
  effectiveness.setOnes();
  bias.setZero();
  for (const ActuatorFault& f : faults_) {
    if (t < f.onset) continue;
    const double level = std::isinf(f.rate) ? 1.0 : 1.0 - std::exp(-f.rate * (t - f.onset));
    effectiveness[f.joint] += level * (f.effectiveness - 1.0);
    bias[f.joint] += level * f.bias;
  }
}

}  // namespace tstune
