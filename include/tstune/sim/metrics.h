// The metrics of one run (docs/equations.md#metrics). Metrics know trajectories
// and times, nothing of controllers: the caller passes the window and the fault times.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "tstune/sim/scenario.h"
#include "tstune/sim/smooth_metrics.h"
#include "tstune/sim/trajectory.h"

namespace tstune {

struct MetricOptions {
  double eps_rel = 1e-2;            // convergence band, relative to the joint's peak error
  double eps_abs = 1e-9;            // joints whose peak error is below it are left out [rad]
  double sliding_tolerance = 1e-6;  // ||s|| at or below it: the sliding surface is reached [rad/s]
  SmoothMetricOptions smooth;       // how the smooth stand-ins are smoothed
  // Filled from the scenario by ForScenario():
  double window_end = 0.0;          // convergence window [0, window_end] [s]
  std::vector<double> fault_times;  // distinct fault onsets before the end, ascending [s]

  // Copies the tolerances and sets the window (first fault, or the end) and fault times.
  MetricOptions ForScenario(const Scenario& scenario) const;
};

enum class ConvergenceStatus { kConverged, kNotConverged, kExcluded };
const char* ConvergenceStatusToString(ConvergenceStatus status);

struct PostFaultError {
  double time = 0.0;          // fault onset [s]
  Eigen::VectorXd max_error;  // max |e_i| from the onset to the end (n) [rad]
};

struct Metrics {
  SimulationStatus status = SimulationStatus::kCompleted;
  double failure_time = std::numeric_limits<double>::quiet_NaN();  // [s], NaN when completed
  Eigen::VectorXd iae, ise, itae;                                  // per joint: [rad s], [rad^2 s], [rad s^2]
  Eigen::VectorXd convergence_time;                                // T_i [s]: +inf not converged, NaN excluded
  std::vector<ConvergenceStatus> convergence;
  double sync_spread = 0.0;      // max T_i - min T_i over counted joints [s]; +inf if any did not converge
  double sliding_time = 0.0;     // t_s, first time ||s|| <= sliding_tolerance [s]; NaN if never
  double direction_drift = 0.0;  // largest angle between e(t) and e(t_s) on [t_s, window_end] [rad]
  double torque_effort = 0.0;    // integral ||tau||^2 dt [N^2 m^2 s]
  Eigen::VectorXd torque_peak;   // max |tau_i| (n) [N m]
  Eigen::VectorXd torque_tv;     // sum |tau_i(k+1) - tau_i(k)| at the record rate (n) [N m]
  std::vector<PostFaultError> post_fault;
  double post_fault_max_error = 0.0;  // max over joints from the first fault to the end [rad]; NaN without faults
  double window_end = 0.0;            // [s]
  SmoothMetrics smooth;               // smooth stand-ins for the local stage (smooth_metrics.h)

  double TotalIae() const { return iae.sum(); }
};

Metrics Evaluate(const Trajectory& trajectory, const MetricOptions& options);

// The last recorded sample at or before window_end, or -1 when there is none.
long LastSampleInWindow(const Trajectory& trajectory, double window_end);

// The smooth stand-ins of a run whose exact metrics (all but .smooth) are `exact`
// (src/sim/smooth_metrics.cc); Evaluate fills Metrics::smooth with it.
SmoothMetrics EvaluateSmooth(const Trajectory& trajectory, const MetricOptions& options, const Metrics& exact);

}  // namespace tstune
