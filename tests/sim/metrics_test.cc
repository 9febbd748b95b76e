// Run metrics on hand-built trajectories with known analytic errors and torques
// (docs/equations.md#metrics).
#include "tstune/sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "support/synthetic_trajectory.h"

namespace tstune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


TEST(Metrics, IntegralsOfExponentialErrorsMatchTheirClosedForms) {
  const double a[] = {0.5, -0.2};
  const double duration = 10.0;
  const Trajectory tr = MakeTrajectory(
      2, duration, 1e-3, [&](double t) { return Eigen::Vector2d(a[0] * std::exp(-t), a[1] * std::exp(-t)).eval(); },
      Zero(2), Zero(2));
  const Metrics m = Evaluate(tr, Window(duration));
  const double decay = std::exp(-duration);
  for (int i = 0; i < 2; ++i) {
    const double magnitude = std::abs(a[i]);
    // Trapezoid rule: relative error h^2 / 12 ~ 1e-7.
    EXPECT_NEAR(m.iae[i], magnitude * (1.0 - decay), 1e-6 * magnitude);
    EXPECT_NEAR(m.ise[i], magnitude * magnitude * (1.0 - decay * decay) / 2.0, 1e-6 * magnitude * magnitude);
    EXPECT_NEAR(m.itae[i], magnitude * (1.0 - (duration + 1.0) * decay), 1e-6 * magnitude);
  }
  EXPECT_NEAR(m.TotalIae(), (0.5 + 0.2) * (1.0 - decay), 1e-6);
}

TEST(Metrics, ConvergenceTimeIsWhereTheRelativeBandIsEntered) {
  // Joints 1, 2: e = a exp(-t), enter 1 % of their peak at ln 100 whatever a is (a relative
  // band); joint 3 decays twice as fast and arrives at ln(100) / 2.
  const Trajectory tr = MakeTrajectory(
      3, 10.0, 1e-3,
      [](double t) {
        return Eigen::Vector3d(0.5 * std::exp(-t), -0.02 * std::exp(-t), 0.3 * std::exp(-2.0 * t)).eval();
      },
      Zero(3), Zero(3));
  const Metrics m = Evaluate(tr, Window(10.0));
  ASSERT_EQ(m.convergence.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.convergence[i], ConvergenceStatus::kConverged) << i;
  // Linear interpolation between samples of a smooth signal: error O(h^2).
  EXPECT_NEAR(m.convergence_time[0], std::log(100.0), 1e-6);
  EXPECT_NEAR(m.convergence_time[1], std::log(100.0), 1e-6);
  EXPECT_NEAR(m.convergence_time[2], std::log(100.0) / 2.0, 1e-6);
  EXPECT_NEAR(m.sync_spread, std::log(100.0) / 2.0, 1e-6);

  // Only the two synchronous joints: spread ~ 0 although their sizes differ 25-fold.
  const Trajectory pair = MakeTrajectory(
      2, 10.0, 1e-3, [](double t) { return Eigen::Vector2d(0.5 * std::exp(-t), -0.02 * std::exp(-t)).eval(); }, Zero(2),
      Zero(2));
  EXPECT_LT(Evaluate(pair, Window(10.0)).sync_spread, 1e-9);
}

TEST(Metrics, TinyJointIsExcludedAndStragglerIsNotConverged) {
  const Trajectory tr = MakeTrajectory(
      3, 10.0, 1e-3,
      [](double t) {
        return Eigen::Vector3d(0.5 * std::exp(-t), 1e-10 * std::exp(-t), 0.4 * std::exp(-0.1 * t)).eval();
      },
      Zero(3), Zero(3));
  MetricOptions options = Window(10.0);
  options.eps_abs = 1e-9;
  Metrics m = Evaluate(tr, options);
  EXPECT_EQ(m.convergence[0], ConvergenceStatus::kConverged);
  EXPECT_EQ(m.convergence[1], ConvergenceStatus::kExcluded);
  EXPECT_TRUE(std::isnan(m.convergence_time[1]));
  // exp(-0.1 t) is still at 37 % of its peak at the window end.
  EXPECT_EQ(m.convergence[2], ConvergenceStatus::kNotConverged);
  EXPECT_EQ(m.convergence_time[2], kInf);
  EXPECT_EQ(m.sync_spread, kInf);

  // Without the straggler (a window where it has converged: exp(-0.1 t) <= 1 % needs
  // t >= 46 s) the excluded joint does not count either: spread 0 with one joint left.
  const Trajectory two = MakeTrajectory(
      2, 10.0, 1e-3, [](double t) { return Eigen::Vector2d(0.5 * std::exp(-t), 1e-10 * std::exp(-t)).eval(); }, Zero(2),
      Zero(2));
  m = Evaluate(two, options);
  EXPECT_EQ(m.convergence[1], ConvergenceStatus::kExcluded);
  EXPECT_EQ(m.sync_spread, 0.0);
  EXPECT_NEAR(m.convergence_time[0], std::log(100.0), 1e-6);
}

TEST(Metrics, FailureInsideTheWindowMeansNotConverged) {
  Trajectory tr = MakeTrajectory(
      2, 4.0, 1e-3, [](double t) { return Eigen::Vector2d(0.5 * std::exp(-3.0 * t), 0.1 * std::exp(-3.0 * t)).eval(); },
      Zero(2), Zero(2));
  EXPECT_TRUE(std::isfinite(Evaluate(tr, Window(10.0)).sync_spread));
  tr.status = SimulationStatus::kNonFinite;
  tr.failure_time = 4.0;
  const Metrics m = Evaluate(tr, Window(10.0));
  EXPECT_EQ(m.status, SimulationStatus::kNonFinite);
  EXPECT_EQ(m.failure_time, 4.0);
  for (ConvergenceStatus s : m.convergence) EXPECT_EQ(s, ConvergenceStatus::kNotConverged);
  EXPECT_EQ(m.sync_spread, kInf);
}

TEST(Metrics, PostFaultErrorSeesTheBumpAfterTheFault) {
  // Joint 1 converges, then a triangular bump of height 0.3 peaks at t = 7 after a fault
  // at 5 s; joint 2 has no bump. The convergence window ends at the first fault.
  auto error = [](double t) {
    const double bump = t >= 5.0 ? 0.3 * std::max(0.0, 1.0 - std::abs(t - 7.0) / 0.5) : 0.0;
    return Eigen::Vector2d(std::exp(-t) + bump, -0.5 * std::exp(-t)).eval();
  };
  const Trajectory tr = MakeTrajectory(2, 10.0, 1e-3, error, Zero(2), Zero(2));
  MetricOptions options = Window(5.0);
  options.fault_times = {5.0, 8.0};
  const Metrics m = Evaluate(tr, options);
  ASSERT_EQ(m.post_fault.size(), 2u);
  EXPECT_EQ(m.post_fault[0].time, 5.0);
  EXPECT_NEAR(m.post_fault[0].max_error[0], 0.3 + std::exp(-7.0), 1e-12);
  EXPECT_NEAR(m.post_fault[0].max_error[1], 0.5 * std::exp(-5.0), 1e-12);
  // After 8 s the bump is over.
  EXPECT_NEAR(m.post_fault[1].max_error[0], std::exp(-8.0), 1e-12);
  EXPECT_NEAR(m.post_fault[1].max_error[1], 0.5 * std::exp(-8.0), 1e-12);
  EXPECT_NEAR(m.post_fault_max_error, 0.3 + std::exp(-7.0), 1e-12);
  // The bump lies outside the convergence window [0, 5].
  EXPECT_EQ(m.window_end, 5.0);
  EXPECT_NEAR(m.convergence_time[0], std::log(100.0), 1e-6);
  EXPECT_NEAR(m.convergence_time[1], std::log(100.0), 1e-6);

  // No faults: NaN, not 0 (there is nothing to report).
  EXPECT_TRUE(std::isnan(Evaluate(tr, Window(10.0)).post_fault_max_error));
}

TEST(Metrics, TorquePeakEffortAndTotalVariation) {
  // tau_1 = sin(2 pi t) over one period; tau_2 = 2, then -1 from t = 0.5 + h/2 (half-way
  // between two samples, where the trapezoid rule is exact for a step).
  const double h = 1e-3;
  auto torque = [h](double t) {
    return Eigen::Vector2d(std::sin(2.0 * M_PI * t), t < 0.5 + h / 2 ? 2.0 : -1.0).eval();
  };
  const Trajectory tr = MakeTrajectory(2, 1.0, h, Zero(2), torque, Zero(2));
  const Metrics m = Evaluate(tr, Window(1.0));
  EXPECT_NEAR(m.torque_peak[0], 1.0, 1e-12);
  EXPECT_EQ(m.torque_peak[1], 2.0);
  // integral sin^2 = 1/2 (trapezoid exact to rounding on a full period), plus 2^2 until
  // the switch at 0.5 + h/2 and 1^2 after it.
  EXPECT_NEAR(m.torque_effort, 0.5 + 4.0 * (0.5 + h / 2) + 1.0 * (0.5 - h / 2), 1e-9);
  // A full sine period varies by 4 (peaks on the grid); the step by 3.
  EXPECT_NEAR(m.torque_tv[0], 4.0, 1e-9);
  EXPECT_NEAR(m.torque_tv[1], 3.0, 1e-12);
}

TEST(Metrics, DirectionDriftIsZeroForAFixedDirectionAndTheAngleForARotatingOne) {
  const Eigen::Vector2d u = Eigen::Vector2d(0.6, -0.8);
  const Trajectory fixed = MakeTrajectory(
      2, 10.0, 1e-3, [&](double t) { return Eigen::Vector2d(u * std::exp(-t)).eval(); }, Zero(2), Zero(2));
  Metrics m = Evaluate(fixed, Window(10.0));
  EXPECT_EQ(m.sliding_time, 0.0);
  EXPECT_LT(m.direction_drift, 1e-12);

  // e turns at 0.1 rad/s; the sliding variable is zero from t = 1 s on.
  const double omega = 0.1;
  auto rotating = [omega](double t) {
    return Eigen::Vector2d(std::exp(-t) * std::cos(omega * t), std::exp(-t) * std::sin(omega * t)).eval();
  };
  auto sliding = [](double t) { return Eigen::Vector2d(t < 1.0 - 1e-9 ? 1.0 : 0.0, 0.0).eval(); };
  const Trajectory turning = MakeTrajectory(2, 10.0, 1e-3, rotating, Zero(2), sliding);
  m = Evaluate(turning, Window(10.0));
  EXPECT_NEAR(m.sliding_time, 1.0, 1e-12);
  EXPECT_NEAR(m.direction_drift, omega * (10.0 - 1.0), 1e-9);

  // The drift only counts while ||e|| > eps_abs: here until t = 5.
  MetricOptions options = Window(10.0);
  options.eps_abs = std::exp(-5.0);
  m = Evaluate(turning, options);
  EXPECT_NEAR(m.direction_drift, omega * (5.0 - 1.0), 2e-3 * omega);

  // Never on the surface: NaN sliding time, no drift.
  const Trajectory never =
      MakeTrajectory(2, 10.0, 1e-3, rotating, Zero(2), [](double) { return Eigen::Vector2d(1.0, 0.0).eval(); });
  m = Evaluate(never, Window(10.0));
  EXPECT_TRUE(std::isnan(m.sliding_time));
  EXPECT_EQ(m.direction_drift, 0.0);
}

TEST(Metrics, ForScenarioUsesTheFirstFaultAsTheWindowEnd) {
  Scenario s = Scenario::Paper();
  std::vector<ActuatorFault> faults(4);
  faults[0].joint = 0;
  faults[0].onset = 12.0;
  faults[1].joint = 1;
  faults[1].onset = 10.0;
  faults[2].joint = 0;
  faults[2].onset = 10.0;  // same onset twice: one fault time
  faults[3].joint = 1;
  faults[3].onset = 25.0;  // after the end: ignored
  s.faults = ActuatorFaults(faults);
  MetricOptions base;
  base.eps_rel = 0.05;
  const MetricOptions o = base.ForScenario(s);
  EXPECT_EQ(o.eps_rel, 0.05);
  EXPECT_EQ(o.window_end, 10.0);
  EXPECT_EQ(o.fault_times, (std::vector<double>{10.0, 12.0}));
  s.faults = ActuatorFaults();
  EXPECT_EQ(base.ForScenario(s).window_end, s.duration);
  EXPECT_TRUE(base.ForScenario(s).fault_times.empty());
}

}  // namespace
}  // namespace tstune
