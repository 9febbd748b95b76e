#include "tstune/sim/scenario.h"

#include <cmath>

namespace tstune {

const char* SimulationModeToString(SimulationMode mode) {
  return mode == SimulationMode::kIdeal ? "ideal" : "sampled";
}

bool StringToSimulationMode(const std::string& name, SimulationMode* mode) {
  if (name == "ideal") { *mode = SimulationMode::kIdeal; return true; }
  if (name == "sampled") { *mode = SimulationMode::kSampled; return true; }
  return false;
}

long Scenario::StepsPerSample() const { return std::lround(sample_period() / dt); }

long Scenario::TotalSteps() const { return std::lround(std::ceil(duration / dt - 1e-9)); }

Scenario Scenario::Paper() {
  Scenario s;
  s.name = "paper";
  s.reference = Waveform(2);
  s.reference.offset() << 0.5, 0.0;
  s.reference.terms() = {{0, WaveShape::kSin, 0.14, 0.5, 0.0, 0.0},
                         {1, WaveShape::kCos, 0.14, 0.5, 0.0, 0.0}};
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
