// The smooth stand-ins of the metrics (tstune/sim/smooth_metrics.h) on hand-built
// trajectories: their values are their definitions, their derivatives along a parameter
// of the trajectory are those of the definitions (chain rule, written out here) and match
// central finite differences, also where the exact metrics have a kink (two joints
// arriving together, two equal torque peaks).
//
// Tolerances: a central difference with step h errs by h^2 f''' / 6. Each stand-in is
// smooth on a known scale s of its parameter (the logistic edge, 0.1 of the band, is
// crossed over about 0.1 / lambda in time, i.e. over 0.1 lambda in lambda; the p-norm
// blends peaks within 1 / p = 1 % of each other; the soft spread on 1e-4 s), and each
// step below is s / 100 or less, so the truncation error is about (h / s)^2 ~ 1e-4 or
// less of the slope; rounding adds eps f / h ~ 1e-10. Relative tolerance: 1e-3.
#include "tstune/sim/smooth_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "support/synthetic_trajectory.h"
#include "tstune/sim/metrics.h"

namespace tstune {
namespace {

constexpr double kRelativeTolerance = 1e-3;

double CentralDifference(const std::function<double(double)>& f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}


// Two joints, e_i(t) = a_i exp(-lambda_i t) on [0, 10] s at 1 kHz, no faults.
Trajectory Decays(double lambda1, double lambda2) {
  return MakeTrajectory(
      2, 10.0, 1e-3,
      [=](double t) { return Eigen::Vector2d(0.5 * std::exp(-lambda1 * t), -0.2 * std::exp(-lambda2 * t)).eval(); },
      Zero(2), Zero(2));
}

// The definition of the time outside the band, and its derivative in lambda, for
// e = a exp(-lambda t) on the trajectory's grid (the band is 1 % of the peak |a|, at t = 0,
// so it does not move with lambda): the trapezoid sum of sigma((|e| - b) / (w b)), and
// d/dlambda through sigma' = sigma (1 - sigma) and d|e|/dlambda = -t |e|.
struct TimeOutside {
  double value = 0.0, slope = 0.0;
};
TimeOutside TimeOutsideBandByDefinition(const Trajectory& tr, int joint, const MetricOptions& o) {
  const double band = o.eps_rel * tr.e.row(joint).head(tr.size()).cwiseAbs().maxCoeff();
  const double w = o.smooth.band_edge_width * band;
  TimeOutside out;
  for (long k = 0; k < tr.size(); ++k) {
    const double weight = k == 0 || k == tr.size() - 1 ? 0.5e-3 : 1e-3;  // trapezoid on the 1 kHz grid
    const double magnitude = std::abs(tr.e(joint, k));
    const double sigma = 1.0 / (1.0 + std::exp(-(magnitude - band) / w));
    out.value += weight * sigma;
    out.slope += weight * sigma * (1.0 - sigma) * (-tr.time[k] * magnitude) / w;
  }
  return out;
}

TEST(SmoothMetrics, SoftPeakLiesBetweenTheMaxAndItsBoundAndScalesLinearly) {
  Eigen::ArrayXd x(5);
  x << 0.3, -2.0, 1.9, 0.0, 1.0;
  const double p = 100.0;
  EXPECT_GE(SoftPeak(x, p), 2.0);
  EXPECT_LE(SoftPeak(x, p), 2.0 * std::pow(5.0, 1.0 / p));
  EXPECT_NEAR(SoftPeak(3.0 * x, p), 3.0 * SoftPeak(x, p), 1e-12);
  EXPECT_EQ(SoftPeak(Eigen::ArrayXd::Zero(4), p), 0.0);
  // One value: the p-norm is |x|.
  EXPECT_DOUBLE_EQ(SoftPeak(Eigen::ArrayXd::Constant(1, -4.0), p), 4.0);
}

TEST(SmoothMetrics, SoftMaxLiesWithinTLnNAboveTheMax) {
  Eigen::ArrayXd x(3);
  x << 1.0, 1.0005, 0.2;
  const double t = 1e-3;
  EXPECT_GE(SoftMax(x, t), 1.0005);
  EXPECT_LE(SoftMax(x, t), 1.0005 + t * std::log(3.0));
  // Two equal values: max + t ln 2.
  EXPECT_NEAR(SoftMax(Eigen::ArrayXd::Constant(2, 7.0), t), 7.0 + t * std::log(2.0), 1e-12);
  EXPECT_NEAR(-SoftMax(-x, t), 0.2, 1e-12);  // the soft min of well separated values is the min
}

TEST(SmoothMetrics, TimeOutsideTheBandIsItsDefinitionAndNearTheArrivalTime) {
  const MetricOptions o = Window(10.0);
  for (const double lambda : {2.0, 5.0, 8.0}) {
    const Trajectory tr = Decays(lambda, lambda);
    const Metrics m = Evaluate(tr, o);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(m.smooth.convergence_time[i], TimeOutsideBandByDefinition(tr, i, o).value, 1e-12) << lambda;
      // The logistic edge blurs the crossing: |e| = b (1 + 0.1 u) for |u| of a few, i.e.
      // within about 0.1 u / lambda of ln(100) / lambda; and it counts exp(-10) ~ 4.5e-5
      // of every second inside the band.
      EXPECT_NEAR(m.smooth.convergence_time[i], m.convergence_time[i], 0.05 / lambda + 5e-4) << lambda;
    }
  }
}

TEST(SmoothMetrics, TimeOutsideTheBandHasTheDerivativeOfItsDefinition) {
  const MetricOptions o = Window(10.0);
  for (const double lambda : {2.0, 5.0, 8.0}) {
    auto time = [&](double l) { return Evaluate(Decays(l, 3.0), o).smooth.convergence_time[0]; };
    const double expected = TimeOutsideBandByDefinition(Decays(lambda, 3.0), 0, o).slope;
    const double fd = CentralDifference(time, lambda, 1e-4 * lambda);
    EXPECT_NEAR(fd, expected, kRelativeTolerance * std::abs(expected)) << lambda;
    // And the slope is about that of ln(100) / lambda, the exact arrival time's.
    EXPECT_NEAR(expected, -std::log(100.0) / (lambda * lambda), 0.1 * std::log(100.0) / (lambda * lambda)) << lambda;
  }
}

TEST(SmoothMetrics, SoftSpreadHasTheDerivativeOfItsDefinitionWhereTheJointsArriveTogether) {
  // Joint 2 decays at 4; joint 1 at 4 (1 + r): r = 0 is where the exact spread
  // |T1 - T2| has its kink; r = +-5e-5 moves T1 by about 1e-4 s, one temperature.
  const MetricOptions o = Window(10.0);
  const double t = o.smooth.spread_temperature;
  for (const double r : {0.0, 5e-5, -5e-5, 1e-3}) {
    const double lambda1 = 4.0 * (1.0 + r);
    auto spread = [&](double l) { return Evaluate(Decays(l, 4.0), o).smooth.sync_spread; };
    const Metrics m = Evaluate(Decays(lambda1, 4.0), o);
    const double t1 = m.smooth.convergence_time[0], t2 = m.smooth.convergence_time[1];
    // Definition: SoftMax(T) + SoftMax(-T); d/dT1 = w+ - w-, the soft max's and the soft min's weights of T1.
    // For two values t ln(e^(T1/t) + e^(T2/t)) + t ln(e^(-T1/t) + e^(-T2/t)) = |d| + 2 t ln(1 + e^(-|d|/t)), d = T1 -
    // T2.
    const double d = std::abs(t1 - t2);
    EXPECT_NEAR(m.smooth.sync_spread, d + 2.0 * t * std::log1p(std::exp(-d / t)), 1e-12);
    const double w_max = 1.0 / (1.0 + std::exp((t2 - t1) / t)), w_min = 1.0 / (1.0 + std::exp((t1 - t2) / t));
    const double expected = (w_max - w_min) * TimeOutsideBandByDefinition(Decays(lambda1, 4.0), 0, o).slope;
    const double fd = CentralDifference(spread, lambda1, 1e-7 * lambda1);
    // At r = 0 the slope is 0 (the joints are interchangeable): an absolute bound there.
    EXPECT_NEAR(fd, expected, kRelativeTolerance * std::abs(expected) + 1e-6) << r;
    if (r == 1e-3) {
      // Well apart (T1 - T2 about 1.2e-3 s, 12 temperatures): the exact spread's slope.
      const double exact =
          CentralDifference([&](double l) { return Evaluate(Decays(l, 4.0), o).sync_spread; }, lambda1, 1e-4 * lambda1);
      EXPECT_NEAR(fd, exact, 0.1 * std::abs(exact));
    }
  }
}

// Torque with two bumps on [0, 6] s at 1 kHz, of heights 10 (1 + theta) at 1 s and 10 at
// 3 s (width 0.05 s): at theta = 0 the exact peak's slope in theta jumps from 0 to 10.
double Bump(double t, double centre) { return std::exp(-0.5 * std::pow((t - centre) / 0.05, 2)); }
Trajectory TwoTorquePeaks(double theta) {
  return MakeTrajectory(
      1, 6.0, 1e-3, [](double t) { return Eigen::VectorXd::Constant(1, 0.1 * std::exp(-t)).eval(); },
      [=](double t) {
        return Eigen::VectorXd::Constant(1, 10.0 * (1.0 + theta) * Bump(t, 1.0) + 10.0 * Bump(t, 3.0)).eval();
      },
      Zero(1));
}

TEST(SmoothMetrics, SoftTorquePeakHasTheDerivativeOfItsDefinitionAcrossTwoEqualPeaks) {
  const MetricOptions o = Window(6.0);
  const double p = o.smooth.peak_order;
  for (const double theta : {0.0, 0.004, -0.004}) {
    const Trajectory tr = TwoTorquePeaks(theta);
    const Metrics m = Evaluate(tr, o);
    const double soft = m.smooth.torque_peak[0];
    EXPECT_GE(soft, m.torque_peak[0]);
    EXPECT_LE(soft, 1.05 * m.torque_peak[0]);  // (samples within 1 % of the peak)^(1/p): tens of samples
    // Definition: (sum |x_k|^p)^(1/p); d/dtheta = sum (x_k / P)^(p - 1) dx_k/dtheta, dx_k/dtheta = 10 bump1(t_k).
    double sum = 0.0, slope = 0.0;
    for (long k = 0; k < tr.size(); ++k) sum += std::pow(std::abs(tr.tau(0, k)), p);
    const double defined = std::pow(sum, 1.0 / p);
    for (long k = 0; k < tr.size(); ++k)
      slope += std::pow(tr.tau(0, k) / defined, p - 1.0) * 10.0 * Bump(tr.time[k], 1.0);
    EXPECT_NEAR(soft, defined, 1e-12 * defined) << theta;
    const double fd = CentralDifference(
        [&](double th) { return Evaluate(TwoTorquePeaks(th), o).smooth.torque_peak[0]; }, theta, 1e-5);
    EXPECT_NEAR(fd, slope, kRelativeTolerance * std::abs(slope)) << theta;
  }
  // Between the exact peak's one-sided slopes, 0 and 10: the two peaks share it.
  const double at_tie =
      CentralDifference([&](double th) { return Evaluate(TwoTorquePeaks(th), o).smooth.torque_peak[0]; }, 0.0, 1e-5);
  EXPECT_GT(at_tie, 3.0);
  EXPECT_LT(at_tie, 7.0);
}

TEST(SmoothMetrics, SoftPostFaultErrorIsThePNormOfTheErrorsFromTheFirstFault) {
  // An error bump of 0.02 (1 + theta) on joint 2 after the fault at 5 s, and an older, larger one before it.
  auto make = [](double theta) {
    return MakeTrajectory(
        2, 8.0, 1e-3,
        [=](double t) {
          return Eigen::Vector2d(0.01 * Bump(t, 6.0), 0.5 * Bump(t, 2.0) + 0.02 * (1.0 + theta) * Bump(t, 6.5)).eval();
        },
        Zero(2), Zero(2));
  };
  MetricOptions o = Window(5.0);
  o.fault_times = {5.0};
  const double p = o.smooth.peak_order;
  const double theta = 0.01;
  const Trajectory tr = make(theta);
  const Metrics m = Evaluate(tr, o);
  double sum = 0.0, slope = 0.0;
  for (long k = 0; k < tr.size(); ++k) {
    if (tr.time[k] < 5.0) continue;
    sum += std::pow(std::abs(tr.e(0, k)), p) + std::pow(std::abs(tr.e(1, k)), p);
  }
  const double defined = std::pow(sum, 1.0 / p);
  for (long k = 0; k < tr.size(); ++k) {
    if (tr.time[k] >= 5.0) slope += std::pow(tr.e(1, k) / defined, p - 1.0) * 0.02 * Bump(tr.time[k], 6.5);
  }
  EXPECT_NEAR(m.smooth.post_fault_max_error, defined, 1e-12 * defined);
  EXPECT_GE(m.smooth.post_fault_max_error, m.post_fault_max_error);
  const double fd =
      CentralDifference([&](double th) { return Evaluate(make(th), o).smooth.post_fault_max_error; }, theta, 1e-5);
  EXPECT_NEAR(fd, slope, kRelativeTolerance * std::abs(slope));
  // No fault: nothing to measure, as for the exact metric.
  EXPECT_TRUE(std::isnan(Evaluate(tr, Window(8.0)).smooth.post_fault_max_error));
}

TEST(SmoothMetrics, JointsTheExactMetricLeavesOutOrNeverConvergedStaySo) {
  // Joint 1 converges, joint 2 is below eps_abs (left out), joint 3 never converges.
  const Trajectory tr = MakeTrajectory(
      3, 10.0, 1e-3, [](double t) { return Eigen::Vector3d(0.5 * std::exp(-t), 1e-12, 0.3 * std::cos(t)).eval(); },
      Zero(3), Zero(3));
  const Metrics m = Evaluate(tr, Window(10.0));
  EXPECT_TRUE(std::isfinite(m.smooth.convergence_time[0]));
  EXPECT_TRUE(std::isnan(m.smooth.convergence_time[1]));
  EXPECT_TRUE(std::isinf(m.smooth.convergence_time[2]));
  EXPECT_TRUE(std::isinf(m.smooth.sync_spread));
  // One counted joint: no spread.
  const Trajectory one = MakeTrajectory(
      2, 10.0, 1e-3, [](double t) { return Eigen::Vector2d(0.5 * std::exp(-t), 0.0).eval(); }, Zero(2), Zero(2));
  EXPECT_EQ(Evaluate(one, Window(10.0)).smooth.sync_spread, 0.0);
}

}  // namespace
}  // namespace tstune
