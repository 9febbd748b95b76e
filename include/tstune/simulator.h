// One closed-loop run: plant, sliding-mode controller and observer, integrated with
// fixed-step RK4 in one of two modes (equations.md, "Two ways to close the loop").
//
// Numerical trouble is an outcome, not an error: a NaN, a state beyond the bound, or a
// lost actuator ends the run with a status and the time it happened.
#pragma once

#include <limits>
#include <memory>
#include <random>

#include <Eigen/Core>

#include "tstune/arm_model.h"
#include "tstune/small_cholesky.h"
#include "tstune/controller.h"
#include "tstune/observer.h"
#include "tstune/plant.h"
#include "tstune/scenario.h"
#include "tstune/trajectory.h"

namespace tstune {

// A run that can be advanced a few steps at a time. All memory is allocated by the
// constructor: Advance() does not touch the heap.
class Simulation {
 public:
  // nominal: the controller's model. The plant is nominal perturbed by scenario.plant.
  // controller.gains must be admissible and scenario valid (config.h checks both).
  Simulation(std::shared_ptr<const ArmModel> nominal, const ControllerSettings& controller,
             const Scenario& scenario);

  // Advances by up to max_steps integrator steps; returns true while the run goes on.
  bool Advance(long max_steps);
  bool finished() const { return finished_; }
  long steps_taken() const { return step_; }
  const Trajectory& trajectory() const { return trajectory_; }
  Trajectory TakeTrajectory() { return std::move(trajectory_); }

 private:
  // Ideal mode: the rate of the full state [q, q', xa, xe_hat] (4n) at time t. With
  // record set, appends the column for this instant to the trajectory.
  bool IdealRate(double t, const Eigen::VectorXd& x, Eigen::VectorXd* rate, bool record);
  // Sampled mode: the rate of the plant state [q, q'] (2n) under the held torque.
  void PlantRate(double t, const Eigen::VectorXd& x, Eigen::VectorXd* rate);
  // Sampled mode: measure, compute and hold tau, step the observer, record.
  void ControllerSample(double t);
  void Rk4Step(bool record);  // one step from t = step_ dt
  bool CheckState(double t);
  void Finish(SimulationStatus status, double t);

  std::shared_ptr<const ArmModel> nominal_;
  Scenario scenario_;
  Plant plant_;
  bool plant_is_nominal_;
  SlidingModeController controller_;
  DisturbanceObserver observer_;
  int n_;
  long steps_per_sample_;
  long total_steps_;
  long step_ = 0;
  bool finished_ = false;
  bool sample_failed_ = false;
  Trajectory trajectory_;

  // State: ideal [q, q', xa, xe_hat] (4n); sampled [q, q'] (2n) with the observer apart.
  Eigen::VectorXd x_, x_stage_, k1_, k2_, k3_, k4_;
  Eigen::VectorXd xa_, xe_hat_, xe_previous_;  // sampled mode observer state (n)
  double reference_time_ = std::numeric_limits<double>::quiet_NaN();  // q_ref_.. hold this time
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};

  // Workspace (n) for one evaluation of the loop.
  DynamicsTerms nominal_terms_;
  SmallCholesky nominal_factor_;
  PlantWorkspace plant_ws_;
  Eigen::VectorXd q_ref_, qd_ref_, qdd_ref_, e_, ed_, sw_, sw_rate_, v_, s_, tau_, qdd_,
      xe_, x_tilde_, xa_rate_, xe_rate_, xe_hat_rate_, d_hat_, d_, q_meas_, qd_meas_;
};

// Runs a whole scenario and returns its trajectory.
Trajectory Simulate(std::shared_ptr<const ArmModel> nominal, const ControllerSettings& controller,
                    const Scenario& scenario);

}  // namespace tstune
