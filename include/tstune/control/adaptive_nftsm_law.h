// The paper's controller 2: a second-order nonsingular fast terminal sliding-mode law with
// an adaptive switching gain (docs/equations.md#adaptive-second-order-nftsm): the surface
// of Yang and Yang (Int. J. Robust Nonlinear Control 21(16), 2011) as Van, Ge and Ren use
// it on a manipulator (IEEE Trans. Cybernetics 47(7), 2017), their equivalent control at
// the acceleration level, and a super-twisting reaching law whose gain adapts as in
// Shtessel, Taleb and Plestan (Automatica 48(5), 2012). Per joint, with r1 = 2:
//   s    = e + k1 sig^r1(e) + k2 sig^r2(e'),  1 < r2 < 2
//   v    = qd'' - sig^(2-r2)(e') (1 + k1 r1 |e|^(r1-1)) / (k2 r2) - a |s|^(1/2) sign(s) + w
//   w'   = -b sign(s),  b = 2 eps a + lambda + 4 eps^2
//   a'   = adaptation sign(|s| - mu) while a > a_min, else adaptation
// No negative power appears (2 - r2 > 0, r1 - 1 > 0): nonsingular. The switching is
// integrated (w), so v is continuous. State: w (n) [rad/s^2] and a - a0 (n), both 0 at t = 0.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "tstune/control/gains.h"
#include "tstune/control/law_signals.h"
#include "tstune/model/lane_math.h"

namespace tstune {

class AdaptiveNftsmLaw {
 public:
  static constexpr double kR1 = 2.0;       // r1 > r2 for every admissible r2
  static constexpr double kEpsilon = 1.0;  // Shtessel et al.'s epsilon and lambda in b(a)
  static constexpr double kLambda = 0.5;
  static constexpr double kMinimumGainFraction = 0.1;  // a_min = a0 / 10

  explicit AdaptiveNftsmLaw(const Gains& gains)
      : k1_(gains["k1"]),
        k2_(gains["k2"]),
        r2_(gains["r2"]),
        a0_(gains["a0"]),
        adaptation_(gains["adaptation"]),
        mu_(gains["mu"]) {}

  // sign(x) |x|^power, the power as the lanes compute it (lane_math.h).
  static double Sig(double x, double power) {
    return x == 0.0 ? 0.0 : std::copysign(lane_math::PowPositive(std::abs(x), power), x);
  }

  template <class Vec>
  void Compute(const LawSignals<Vec>& in, const double* state, const LawOutputs<Vec>& out) const {
    const Eigen::Index n = in.e.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double e = in.e[i], ed = in.ed[i];
      static_assert(kR1 == 2.0, "sig^r1(e) = e |e| and |e|^(r1 - 1) = |e| below");
      const double s = e + k1_ * (e * std::abs(e)) + k2_ * Sig(ed, r2_);
      const double sign = s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
      const double w = state[i];
      const double a = a0_ + state[n + i];
      const double b = 2.0 * kEpsilon * a + kLambda + 4.0 * kEpsilon * kEpsilon;
      const double equivalent = Sig(ed, 2.0 - r2_) * (1.0 + k1_ * kR1 * std::abs(e)) / (k2_ * r2_);
      out.s[i] = s;
      out.v[i] = in.qdd_ref[i] - equivalent - a * std::sqrt(std::abs(s)) * sign + w;
      out.state_rate[i] = -b * sign;
      const bool above_floor = a > kMinimumGainFraction * a0_;
      out.state_rate[n + i] = above_floor ? adaptation_ * (std::abs(s) > mu_ ? 1.0 : -1.0) : adaptation_;
    }
  }

 private:
  // [1/rad], [s^r2 rad^(1-r2)], [1], [rad^(1/2)/s^2], [rad^(1/2)/s^3], [rad]
  double k1_, k2_, r2_, a0_, adaptation_, mu_;
};

}  // namespace tstune
