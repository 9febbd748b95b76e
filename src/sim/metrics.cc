#include "tstune/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tstune/control/sig_power.h"

namespace tstune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// T_i on samples [0, last] of joint i, or +inf when the joint is outside its band at the end.
double ConvergenceTime(const Trajectory& tr, int joint, long last, double band) {
  long k = last;
  while (k >= 0 && std::abs(tr.e(joint, k)) <= band) --k;
  if (k == last) return kInf;
  if (k < 0) return tr.time[0];
  const double a = std::abs(tr.e(joint, k)), b = std::abs(tr.e(joint, k + 1));
  const double fraction = (a - band) / (a - b);  // a > band >= b
  return tr.time[k] + fraction * (tr.time[k + 1] - tr.time[k]);
}

}  // namespace

MetricOptions MetricOptions::ForScenario(const Scenario& scenario) const {
  MetricOptions o = *this;
  o.fault_times.clear();
  for (const ActuatorFault& f : scenario.faults.faults()) {
    if (f.onset < scenario.duration) o.fault_times.push_back(f.onset);
  }
  std::sort(o.fault_times.begin(), o.fault_times.end());
  o.fault_times.erase(std::unique(o.fault_times.begin(), o.fault_times.end()), o.fault_times.end());
  o.window_end = o.fault_times.empty() ? scenario.duration : o.fault_times.front();
  return o;
}

const char* ConvergenceStatusToString(ConvergenceStatus status) {
  switch (status) {
    case ConvergenceStatus::kConverged: return "converged";
    case ConvergenceStatus::kNotConverged: return "not_converged";
    case ConvergenceStatus::kExcluded: return "excluded";
  }
  return "unknown";
}

// About 80 lines: every metric in one pass over the recorded samples (integrals, peaks,
// variation, post-fault maxima), then the convergence band; parts would each walk the run.
Metrics Evaluate(const Trajectory& tr, const MetricOptions& options) {
  const int n = tr.dof();
  const long size = tr.size();
  Metrics m;
  m.status = tr.status;
  m.failure_time = tr.failure_time;
  m.window_end = options.window_end;
  m.iae = m.ise = m.itae = Eigen::VectorXd::Zero(n);
  m.torque_peak = m.torque_tv = Eigen::VectorXd::Zero(n);

  // Trapezoid integrals on the recorded grid; peak and total variation of the torque.
  for (long k = 0; k < size; ++k) {
    m.torque_peak = m.torque_peak.cwiseMax(tr.tau.col(k).cwiseAbs());
    if (k == 0) continue;
    const double h = tr.time[k] - tr.time[k - 1];
    const auto a = tr.e.col(k - 1).cwiseAbs();
    const auto b = tr.e.col(k).cwiseAbs();
    m.iae += 0.5 * h * (a + b);
    m.ise += 0.5 * h * (a.cwiseAbs2() + b.cwiseAbs2());
    m.itae += 0.5 * h * (tr.time[k - 1] * a + tr.time[k] * b);
    m.torque_effort += 0.5 * h * (tr.tau.col(k - 1).squaredNorm() + tr.tau.col(k).squaredNorm());
    m.torque_tv += (tr.tau.col(k) - tr.tau.col(k - 1)).cwiseAbs();
  }

  // Convergence on the window [0, window_end]; a run that failed inside it never converged.
  const long last = LastSampleInWindow(tr, options.window_end);
  const bool failed_in_window = tr.status != SimulationStatus::kCompleted && tr.failure_time <= options.window_end;
  m.convergence_time = Eigen::VectorXd::Constant(n, kNaN);
  m.convergence.assign(n, ConvergenceStatus::kExcluded);
  double earliest = kInf, latest = -kInf;
  for (int i = 0; i < n; ++i) {
    double t = kInf;
    if (!failed_in_window && last >= 0) {
      const double peak = tr.e.row(i).head(last + 1).cwiseAbs().maxCoeff();
      if (peak < options.eps_abs) continue;  // left out: nothing to converge from
      t = ConvergenceTime(tr, i, last, options.eps_rel * peak);
    }
    m.convergence_time[i] = t;
    m.convergence[i] = std::isinf(t) ? ConvergenceStatus::kNotConverged : ConvergenceStatus::kConverged;
    earliest = std::min(earliest, t);
    latest = std::max(latest, t);
  }
  m.sync_spread = earliest == kInf && latest == -kInf ? 0.0 : std::isinf(latest) ? kInf : latest - earliest;

  // Direction drift after the sliding surface is reached.
  m.sliding_time = kNaN;
  long ks = -1;
  for (long k = 0; k <= last; ++k) {
    if (tr.s.col(k).norm() <= options.sliding_tolerance) {
      ks = k;
      break;
    }
  }
  if (ks >= 0) {
    m.sliding_time = tr.time[ks];
    const Eigen::VectorXd direction = tr.e.col(ks);
    for (long k = ks; k <= last && direction.norm() > options.eps_abs; ++k) {
      if (tr.e.col(k).norm() <= options.eps_abs) break;
      m.direction_drift = std::max(m.direction_drift, AngleBetween(tr.e.col(k), direction));
    }
  }

  // After each fault: the largest error to the end.
  m.post_fault_max_error = options.fault_times.empty() ? kNaN : 0.0;
  for (double onset : options.fault_times) {
    PostFaultError p{onset, Eigen::VectorXd::Zero(n)};
    if (tr.status != SimulationStatus::kCompleted && !(tr.failure_time > onset)) {
      p.max_error.setConstant(kNaN);  // the run ended before this fault: nothing to measure
    }
    for (long k = 0; k < size; ++k) {
      if (tr.time[k] >= onset) p.max_error = p.max_error.cwiseMax(tr.e.col(k).cwiseAbs());
    }
    m.post_fault_max_error = p.max_error.hasNaN() ? kNaN : std::max(m.post_fault_max_error, p.max_error.maxCoeff());
    m.post_fault.push_back(p);
  }
  m.smooth = EvaluateSmooth(tr, options, m);
  return m;
}

long LastSampleInWindow(const Trajectory& tr, double window_end) {
  long last = -1;
  while (last + 1 < tr.size() && tr.time[last + 1] <= window_end + 1e-12) ++last;
  return last;
}

}  // namespace tstune
