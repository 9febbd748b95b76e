#include "tstune/sim/smooth_metrics.h"

#include <cmath>
#include <limits>
#include <vector>

#include "tstune/sim/metrics.h"

namespace tstune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Time outside the band on samples [0, last] of a joint: the trapezoid integral of the
// logistic step in |e| at the band's edge [s].
double TimeOutsideBand(const Trajectory& tr, int joint, long last, double band, double edge_width) {
  const double scale = 1.0 / (edge_width * band);
  auto outside = [&](long k) { return LogisticStep((std::abs(tr.e(joint, k)) - band) * scale); };
  double total = 0.0, previous = outside(0);
  for (long k = 1; k <= last; ++k) {
    const double current = outside(k);
    total += 0.5 * (tr.time[k] - tr.time[k - 1]) * (previous + current);
    previous = current;
  }
  return total;
}

}  // namespace

double LogisticStep(double x) {
  // Written so that exp never overflows.
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double SoftPeak(const Eigen::Ref<const Eigen::ArrayXd, 0, Eigen::InnerStride<>>& values, double p) {
  if (values.size() == 0) return 0.0;
  const double peak = values.abs().maxCoeff();
  if (peak == 0.0) return 0.0;
  // Scaled by the peak so that x^p cannot overflow; the scale cancels (homogeneous of
  // degree 1), so the result is smooth although the peak is not. Samples below 0.6 of the
  // peak add less than 0.6^100 ~ 1e-22 each (p = 100): skipped, for speed.
  const double skip_below = peak * std::pow(1e-22, 1.0 / p);
  double sum = 0.0;
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    const double x = std::abs(values[k]);
    if (x >= skip_below) sum += std::pow(x / peak, p);
  }
  return peak * std::pow(sum, 1.0 / p);
}

double SoftMax(const Eigen::Ref<const Eigen::ArrayXd>& values, double t) {
  const double top = values.maxCoeff();
  return top + t * std::log((values - top).unaryExpr([t](double x) { return std::exp(x / t); }).sum());
}

SmoothMetrics EvaluateSmooth(const Trajectory& tr, const MetricOptions& options, const Metrics& exact) {
  const int n = tr.dof();
  const SmoothMetricOptions& o = options.smooth;
  SmoothMetrics m;
  const long last = LastSampleInWindow(tr, options.window_end);

  // Convergence: the same joints as the exact metric, the same band.
  m.convergence_time = Eigen::VectorXd::Constant(n, kNaN);
  std::vector<double> counted;
  bool never = false;
  for (int i = 0; i < n; ++i) {
    if (exact.convergence[i] == ConvergenceStatus::kExcluded) continue;
    if (exact.convergence[i] == ConvergenceStatus::kNotConverged) {
      m.convergence_time[i] = kInf;
      never = true;
      continue;
    }
    const double band = options.eps_rel * tr.e.row(i).head(last + 1).cwiseAbs().maxCoeff();
    m.convergence_time[i] = TimeOutsideBand(tr, i, last, band, o.band_edge_width);
    counted.push_back(m.convergence_time[i]);
  }
  if (never) {
    m.sync_spread = kInf;
  } else if (counted.size() >= 2) {
    const Eigen::Map<const Eigen::ArrayXd> times(counted.data(), static_cast<Eigen::Index>(counted.size()));
    m.sync_spread = SoftMax(times, o.spread_temperature) + SoftMax(-times, o.spread_temperature);
  }

  // Peaks.
  m.torque_peak = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    m.torque_peak[i] = SoftPeak(tr.tau.row(i).head(tr.size()).transpose().array(), o.peak_order);
  if (!std::isnan(exact.post_fault_max_error)) {
    long first = 0;
    while (first < tr.size() && tr.time[first] < options.fault_times.front()) ++first;
    const long count = tr.size() - first;
    // The columns are contiguous: all joints' errors from the first fault on, as one array.
    const Eigen::Map<const Eigen::ArrayXd> after(tr.e.data() + first * n, count * n);
    m.post_fault_max_error = SoftPeak(after, o.peak_order);
  }
  return m;
}

}  // namespace tstune
