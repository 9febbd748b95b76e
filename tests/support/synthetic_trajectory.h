// Hand-built trajectories for the metric tests: errors and torques given as functions of
// time, and the metric options of a window with no faults.
#pragma once

#include <cmath>
#include <functional>

#include <Eigen/Core>

#include "tstune/sim/metrics.h"
#include "tstune/sim/trajectory.h"

namespace tstune {

using Signal = std::function<Eigen::VectorXd(double)>;

// A trajectory on t = 0, h, ..., duration with e(t) = error(t) (q_ref = 0), the given
// torque and sliding variable; q', d, d_hat are zero.
inline Trajectory MakeTrajectory(int n, double duration, double h, const Signal& error, const Signal& torque,
                                 const Signal& sliding) {
  const long steps = std::lround(duration / h);
  Trajectory tr(n, steps + 1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (long k = 0; k <= steps; ++k) {
    const double t = duration * static_cast<double>(k) / static_cast<double>(steps);  // 5.0 is 5.0
    tr.Append(t, error(t), zero, zero, torque(t), zero, zero, sliding(t));
  }
  tr.end_time = duration;
  return tr;
}

// Metric options whose convergence window ends at `end` [s], no faults.
inline MetricOptions Window(double end) {
  MetricOptions o;
  o.window_end = end;
  return o;
}

inline Signal Zero(int n) {
  return [n](double) { return Eigen::VectorXd(Eigen::VectorXd::Zero(n)); };
}

}  // namespace tstune
