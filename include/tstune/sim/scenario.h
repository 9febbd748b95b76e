// Everything one closed-loop run needs besides the arm and the controller: reference,
// disturbance, friction, faults, plant perturbation, initial state, and how to integrate.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "tstune/model/actuator_faults.h"
#include "tstune/model/arm_model.h"
#include "tstune/model/friction.h"
#include "tstune/sim/waveform.h"

namespace tstune {

enum class SimulationMode {
  kIdeal,    // controller and observer at every RK4 stage, the loop closed exactly
  kSampled,  // controller at sample_rate, zero-order hold, one-sample-old acceleration
};
const char* SimulationModeToString(SimulationMode mode);
bool StringToSimulationMode(const std::string& name, SimulationMode* mode);

// Seeded Gaussian measurement noise on q and q' (sampled mode only).
struct SensorNoise {
  std::uint64_t seed = 1;
  double position_std = 0.0;  // [rad]
  double velocity_std = 0.0;  // [rad/s]
  bool enabled() const { return position_std > 0.0 || velocity_std > 0.0; }
};

struct Scenario {
  std::string name = "paper";
  Waveform reference;    // q_d(t) (n) [rad]
  Waveform disturbance;  // tau_d(t) (n) [N m]
  Friction friction;
  ActuatorFaults faults;
  PlantPerturbation plant;
  Eigen::VectorXd initial_q;               // q(0) (n) [rad]
  Eigen::VectorXd initial_qd;              // q'(0) (n) [rad/s]
  Eigen::VectorXd initial_observer_error;  // x~(0) = xe_hat(0) - xe(0) (n) [rad/s]
  SimulationMode mode = SimulationMode::kIdeal;
  double duration = 20.0;       // [s]
  double dt = 1e-4;             // RK4 step [s]
  double sample_rate = 1000.0;  // controller rate in sampled mode, and the record rate [Hz]
  SensorNoise noise;
  Eigen::VectorXd torque_limit;  // |tau_i| <= limit_i (n) [N m]; empty: no limit
  double state_bound = 1e3;      // the run has diverged when any |q_i| or |q'_i| exceeds it

  int dof() const { return static_cast<int>(initial_q.size()); }
  double sample_period() const { return 1.0 / sample_rate; }
  // Integrator steps per controller sample (and per recorded row).
  long StepsPerSample() const;
  long TotalSteps() const;

  // The paper's two-link scenario (docs/equations.md#plant, #time-signals): reference, disturbance, faults at 10 s
  // and 12 s, q(0) = (1, 0), 20 s, ideal mode, project-default friction.
  static Scenario Paper();
};

}  // namespace tstune
