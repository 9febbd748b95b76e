#include "tstune/sim/scenario.h"

#include <cmath>

#include "sim/check.h"
#include "tstune/enum_names.h"

namespace tstune {
namespace {

bool ValidWaveform(const Waveform& w, int n) {
  if (w.channels() != n) return false;
  for (const SinusoidTerm& term : w.terms()) {
    if (term.channel < 0 || term.channel >= n) return false;
  }
  return true;
}

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

// Whole steps per controller sample (the io layer's rule, same tolerance): the sampled
// loop's observer steps by the sample period, the record grid by whole steps.
bool DtDividesTheSamplePeriod(const Scenario& s) {
  const double ts = s.sample_period();
  return s.StepsPerSample() >= 1 && std::abs(static_cast<double>(s.StepsPerSample()) * s.dt - ts) <= 1e-9 * ts;
}

}  // namespace

// The io layer validates configs with messages; a Scenario built in C++ can still break these.
void CheckRunnable(const Scenario& scenario, int dof, int fixed_size) {
  const int n = dof;
  TSTUNE_CHECK(n >= 1);
  TSTUNE_CHECK(fixed_size == Eigen::Dynamic || fixed_size == n);
  TSTUNE_CHECK(scenario.initial_q.size() == n);
  TSTUNE_CHECK(scenario.initial_qd.size() == n);
  TSTUNE_CHECK(scenario.initial_observer_error.size() == n);
  TSTUNE_CHECK(ValidWaveform(scenario.reference, n));
  TSTUNE_CHECK(ValidWaveform(scenario.disturbance, n));
  TSTUNE_CHECK(scenario.friction.viscous.size() == n);
  TSTUNE_CHECK(scenario.friction.coulomb.size() == n);
  TSTUNE_CHECK(scenario.friction.smoothing_velocity.size() == n);
  for (const ActuatorFault& fault : scenario.faults.faults()) TSTUNE_CHECK(fault.joint >= 0 && fault.joint < n);
  TSTUNE_CHECK(scenario.torque_limit.size() == 0 || scenario.torque_limit.size() == n);
  TSTUNE_CHECK(PositiveFinite(scenario.dt));
  TSTUNE_CHECK(PositiveFinite(scenario.duration));
  TSTUNE_CHECK(PositiveFinite(scenario.sample_rate));
  TSTUNE_CHECK(DtDividesTheSamplePeriod(scenario));
}

namespace {
constexpr EnumName<SimulationMode> kModeNames[] = {{SimulationMode::kIdeal, "ideal"},
                                                   {SimulationMode::kSampled, "sampled"}};
}  // namespace

const char* SimulationModeToString(SimulationMode mode) { return NameOf(kModeNames, mode); }

bool StringToSimulationMode(const std::string& name, SimulationMode* mode) { return ValueInto(kModeNames, name, mode); }

long Scenario::StepsPerSample() const { return std::lround(sample_period() / dt); }

long Scenario::TotalSteps() const { return std::lround(std::ceil(duration / dt - 1e-9)); }

Scenario Scenario::Paper() {
  Scenario s;
  s.name = "paper";
  s.reference = Waveform(2);
  s.reference.offset() << 0.5, 0.0;
  s.reference.terms() = {{0, WaveShape::kSin, 0.14, 0.5, 0.0, 0.0}, {1, WaveShape::kCos, 0.14, 0.5, 0.0, 0.0}};
  s.disturbance = Waveform(2);
  s.disturbance.terms() = {{0, WaveShape::kCos, 0.8, 0.01, 0.0, 0.0},
                           {0, WaveShape::kSin, 2.5, 0.1, 0.0, 0.0},
                           {1, WaveShape::kCos, 2.2, 0.0, 0.04, 0.0},
                           {1, WaveShape::kCos, 1.5, 0.1, 0.0, 0.0}};
  s.friction = Friction::Default(2);
  ActuatorFault joint1;
  joint1.joint = 0;
  joint1.onset = 10.0;
  joint1.effectiveness = 0.7;
  ActuatorFault joint2;
  joint2.joint = 1;
  joint2.onset = 12.0;
  joint2.effectiveness = 0.15;
  s.faults = ActuatorFaults({joint1, joint2});
  s.initial_q = Eigen::Vector2d(1.0, 0.0);
  s.initial_qd = Eigen::VectorXd::Zero(2);
  s.initial_observer_error = Eigen::VectorXd::Zero(2);
  return s;
}

}  // namespace tstune
