// Smooth stand-ins for the metrics whose definitions are not differentiable in the
// recorded samples: a convergence time from the last band crossing (it jumps when an
// oscillation touches the band), a spread from a max and a min over joints (a kink where
// two joints arrive together, which is where the tuner drives them), peaks from a max
// over samples (a kink where the largest sample moves to another peak). Computed from the
// same recorded run as the other metrics, for the local stage's residuals only: the cost
// the tuner ranks points by keeps the exact metrics (docs/history/tuner-log.md#smooth-residuals-for-the-local-stage).
#pragma once

#include <limits>

#include <Eigen/Core>

namespace tstune {

struct SmoothMetricOptions {
  // The band's edge is a logistic step in |e| whose scale is this fraction of the band:
  // a sample counts as outside with weight 1 / (1 + exp(-(|e| - band) / (width band))).
  // Wider than one sample's change of |e| near arrival, so that the sum over the 1 kHz
  // record varies smoothly with the gains.
  double band_edge_width = 0.1;
  // [s] temperature of the log-sum-exp soft max and soft min of the convergence times.
  // Two joints arriving together have a soft spread of 2 ln 2 times it; a tenth of a
  // 1 kHz sample period, below which a spread is not resolved anyway.
  double spread_temperature = 1e-4;
  // p of the p-norms that stand for maxima over samples: ||x||_p >= max |x|, within a
  // factor (samples near the peak)^(1/p); p = 100 blends peaks within about 1 % of each other.
  double peak_order = 100.0;
};

struct SmoothMetrics {
  // Per joint (n): the time spent outside the band on the convergence window, the integral
  // of the logistic step above [s]; +inf where the exact time is +inf (not converged or
  // failed in the window), NaN where the joint is left out.
  Eigen::VectorXd convergence_time;
  // Soft max minus soft min (log-sum-exp, spread_temperature) of the counted joints'
  // convergence_time [s]; 0 with fewer than two counted joints; +inf if one is +inf.
  double sync_spread = 0.0;
  // Per joint (n): the p-norm of |tau_i| over all samples [N m] (>= the exact peak).
  Eigen::VectorXd torque_peak;
  // The p-norm of |e| over joints and samples from the first fault on [rad]; NaN where the
  // exact post_fault_max_error is NaN (no fault, or the run ended before one).
  double post_fault_max_error = std::numeric_limits<double>::quiet_NaN();
};

// The p-norm (sum |x_k|^p)^(1/p) of the values, >= max |x_k|; 0 when they are all 0.
// Smooth in the values wherever one is nonzero (p > 1).
double SoftPeak(const Eigen::Ref<const Eigen::ArrayXd, 0, Eigen::InnerStride<>>& values, double p);

// Log-sum-exp soft max of the values at temperature t > 0: t ln sum exp(x_k / t), in
// [max x, max x + t ln n]. Smooth in the values. Soft min is -SoftMax(-x).
double SoftMax(const Eigen::Ref<const Eigen::ArrayXd>& values, double t);

// The logistic step 1 / (1 + exp(-x)).
double LogisticStep(double x);

}  // namespace tstune
