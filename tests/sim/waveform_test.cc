// The time signals: exact derivatives of the waveform, and the grid sampler that replaces
// its sines and cosines by phasor rotations without drifting from it.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Core>

#include "sim/waveform_sampler.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/waveform.h"

namespace tstune {
namespace {

// The paper's disturbance on joint 2 has the chirp cos(0.04 t^2); add a phase and a fast
// term so that every branch of the formulas is exercised.
Waveform TestWaveform() {
  Waveform w = Scenario::Paper().disturbance;
  w.terms().push_back({0, WaveShape::kSin, 0.7, 30.0, 0.5, 0.3});
  return w;
}

TEST(Waveform, DerivativesMatchFiniteDifferences) {
  const Waveform w = TestWaveform();
  Eigen::VectorXd v(2), d1(2), d2(2), vp(2), vm(2), unused(2);
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 4.0, 13.9}) {
    w.Evaluate(t, v, d1, d2);
    w.Evaluate(t + h, vp, unused, unused);
    w.Evaluate(t - h, vm, unused, unused);
    EXPECT_LT(((vp - vm) / (2 * h) - d1).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    EXPECT_LT(((vp - 2 * v + vm) / (h * h) - d2).cwiseAbs().maxCoeff(), 1e-3) << "t = " << t;
  }
}

// The waveform and its derivatives in extended precision: the truth both double
// evaluations are measured against.
void EvaluateLongDouble(const Waveform& w, double t, long double out[3][2]) {
  for (int c = 0; c < 2; ++c) {
    out[0][c] = w.offset()[c];
    out[1][c] = out[2][c] = 0.0L;
  }
  const long double tl = t;
  for (const SinusoidTerm& term : w.terms()) {
    const long double arg = (term.omega + static_cast<long double>(term.chirp) * tl) * tl + term.phase;
    const long double rate = term.omega + 2.0L * term.chirp * tl;
    const long double s = std::sin(arg), co = std::cos(arg);
    const long double f = term.shape == WaveShape::kSin ? s : co;
    const long double df = term.shape == WaveShape::kSin ? co : -s;
    out[0][term.channel] += term.amplitude * f;
    out[1][term.channel] += term.amplitude * df * rate;
    out[2][term.channel] += term.amplitude * (-f * rate * rate + df * 2.0L * term.chirp);
  }
}

TEST(WaveformSampler, IsAsAccurateAsTheExactWaveformOverALongRun) {
  const Waveform w = TestWaveform();
  const double spacing = 5e-5;  // RK4 at dt = 1e-4
  WaveformSampler sampler(w, spacing);
  Eigen::VectorXd v[3] = {Eigen::VectorXd(2), Eigen::VectorXd(2), Eigen::VectorXd(2)};
  Eigen::VectorXd e[3] = {Eigen::VectorXd(2), Eigen::VectorXd(2), Eigen::VectorXd(2)};
  double sampler_error[3] = {0, 0, 0}, exact_error[3] = {0, 0, 0};
  const long points = 400001;  // 20 s
  for (long k = 0; k < points; ++k) {
    const double t = static_cast<double>(k) * spacing;
    sampler.Evaluate(t, v[0], v[1], v[2]);
    w.Evaluate(t, e[0], e[1], e[2]);
    if (k % WaveformSampler::kAnchorInterval == 0) {
      ASSERT_EQ(v[0], e[0]) << "an anchor point is the exact waveform, k = " << k;
    }
    if (k % 7 != 0) continue;  // extended precision is slow; every 7th point samples all phases
    long double truth[3][2];
    EvaluateLongDouble(w, t, truth);
    for (int j = 0; j < 3; ++j) {
      for (int c = 0; c < 2; ++c) {
        sampler_error[j] = std::max(sampler_error[j], static_cast<double>(std::abs(v[j][c] - truth[j][c])));
        exact_error[j] = std::max(exact_error[j], static_cast<double>(std::abs(e[j][c] - truth[j][c])));
      }
    }
  }
  // sin and cos of an argument that is itself rounded (|arg| up to 600 rad here) err by
  // ulp(arg) ~ 1e-13; the rotations add at most kAnchorInterval roundings of their own.
  // A wrong phase increment would err by 1e-3 and more.
  const double scale[3] = {1.0, 30.0, 900.0};  // the largest d^j arg / dt^j of the terms
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(sampler_error[j], 2.0 * exact_error[j] + 1e-13 * scale[j]) << "derivative " << j;
    EXPECT_LT(sampler_error[j], 1e-12 * scale[j]) << "derivative " << j;
  }
}

TEST(WaveformSampler, ValueDependsOnTheGridPointNotOnTheOrderOfCalls) {
  const Waveform w = TestWaveform();
  const double spacing = 5e-5;
  WaveformSampler sequential(w, spacing);
  WaveformSampler jumping(w, spacing);
  Eigen::VectorXd a(2), a1(2), a2(2), b(2), b1(2), b2(2);
  for (long k = 0; k <= 1000; ++k) sequential.Evaluate(k * spacing, a, a1, a2);
  jumping.Evaluate(777 * spacing, b, b1, b2);  // a jump forward, then one back
  jumping.Evaluate(1000 * spacing, b, b1, b2);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a1, b1);
  EXPECT_EQ(a2, b2);
  jumping.Evaluate(3 * spacing, b, b1, b2);
  sequential.Evaluate(3 * spacing, a, a1, a2);
  EXPECT_EQ(a, b);
  // Strided calls (a controller sampling every 20 grid points) rotate on from the last
  // point within an anchor interval, and still give the bits of a sequential walk.
  WaveformSampler walk(w, spacing), strided(w, spacing);
  for (long k = 0; k <= 2000; ++k) {
    walk.Evaluate(k * spacing, a, a1, a2);
    if (k % 20 != 0) continue;
    strided.Evaluate(k * spacing, b, b1, b2);
    ASSERT_EQ(a, b) << "k = " << k;
    ASSERT_EQ(a2, b2) << "k = " << k;
  }
}

TEST(WaveformSampler, TimesOffTheGridAndNoGridAreExact) {
  const Waveform w = TestWaveform();
  WaveformSampler on_grid(w, 5e-5);
  WaveformSampler no_grid(w, 0.0);
  Eigen::VectorXd v(2), d1(2), d2(2), ev(2), e1(2), e2(2);
  for (double t : {1.23456789e-5, 3.3333333, 17.0000001}) {
    w.Evaluate(t, ev, e1, e2);
    on_grid.Evaluate(t, v, d1, d2);
    EXPECT_EQ(v, ev);
    EXPECT_EQ(d2, e2);
    no_grid.Evaluate(t, v, d1, d2);
    EXPECT_EQ(v, ev);
    no_grid.Evaluate(t, v);
    w.Evaluate(t, ev);
    EXPECT_EQ(v, ev);
  }
}

}  // namespace
}  // namespace tstune
