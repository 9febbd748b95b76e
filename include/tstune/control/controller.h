// The sliding-mode control law (docs/equations.md#controller, paper eqs. 38-44):
//   s = e' + s_w(e),  tau = M (qd'' - s_w' - zeta2 sig^p2(s) - varrho2 sig^g2(s)) + C q' + G - d_hat
// This class computes the acceleration-level part v = qd'' - s_w' - ...; the simulator
// adds the model terms and the observer's d_hat, so the law knows no dynamics.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "tstune/control/gains.h"
#include "tstune/control/sig_power.h"

namespace tstune {

enum class ControlLaw {
  kTimeSynchronized,  // sig^a(x) = ||x||^a x/||x||: all joints arrive together
  kElementwise,       // sign(x_i)|x_i|^a per joint: the contrast law
};
const char* ControlLawToString(ControlLaw law);
bool StringToControlLaw(const std::string& name, ControlLaw* law);

struct ControllerSettings {
  ControlLaw law = ControlLaw::kTimeSynchronized;
  Gains gains;
  bool observer = true;  // compensate with the disturbance observer's d_hat
};

class SlidingModeController {
 public:
  // settings.gains must satisfy ValidateGains.
  explicit SlidingModeController(const ControllerSettings& settings);

  const ControllerSettings& settings() const { return settings_; }
  const SwitchingCoefficients& switching() const { return k_; }

  // The surface term s_w(e) (n) [rad/s] and its time derivative s_w' (n) [rad/s^2] for
  // tracking error e (n) [rad] and its rate ed (n) [rad/s]. Vectors are Eigen column
  // vectors of one type (fixed-size in the simulator, VectorXd elsewhere).
  template <class Vec>
  void SlidingSurface(const Vec& e, const Vec& ed, Vec& sw, Vec& sw_rate) const;

  // The commanded acceleration v (n) [rad/s^2] and the sliding variable s (n) [rad/s], given
  // e, ed and the reference acceleration qdd_ref (n) [rad/s^2]. sw, sw_rate are outputs too.
  template <class Vec>
  void Compute(const Vec& e, const Vec& ed, const Vec& qdd_ref, Vec& sw, Vec& sw_rate, Vec& v, Vec& s) const;

 private:
  ControllerSettings settings_;
  SwitchingCoefficients k_;
};

// ---------------------------------------------------------------------------------------
// Implementation (templates: the simulator instantiates them for fixed-size vectors).

template <class Vec>
void SlidingModeController::SlidingSurface(const Vec& e, const Vec& ed, Vec& sw, Vec& sw_rate) const {
  const Gains& g = settings_.gains;
  if (settings_.law == ControlLaw::kTimeSynchronized) {
    // From ||e||^2: log ||e|| = log(||e||^2) / 2 needs no square root.
    const double r2 = e.squaredNorm();
    const double radial = e.dot(ed);  // e^T e'
    if (r2 > g.xi * g.xi) {
      // zeta1 sig^p1(e) + varrho1 sig^g1(e) = (a + b) e (sig_power.h).
      const double log_r = LogNorm(r2);
      const double a = g.zeta1 * SigPowerScale(log_r, g.p1);
      const double b = g.varrho1 * SigPowerScale(log_r, g.g1);
      const double rho2 = a + b;
      const double rho1 = ((g.p1 - 1.0) * a + (g.g1 - 1.0) * b) / r2;
      sw = rho2 * e;
      sw_rate = (rho1 * radial) * e + rho2 * ed;
    } else {
      // Polynomial surface: no ||e||^(p1-3) near e = 0 (singularity avoidance).
      const double r = std::sqrt(r2);
      const double r3 = r2 * r;
      sw = (k_.k1 + k_.k2 * r3) * e;
      sw_rate = (3.0 * k_.k2 * r * radial) * e + (k_.k1 + k_.k2 * r3) * ed;
    }
    return;
  }
  for (Eigen::Index i = 0; i < e.size(); ++i) {  // element-wise contrast law
    const double r = std::abs(e[i]);
    if (r > g.xi) {
      const double a = g.zeta1 * ElementwisePowerScale(r, g.p1);
      const double b = g.varrho1 * ElementwisePowerScale(r, g.g1);
      sw[i] = (a + b) * e[i];
      sw_rate[i] = (g.p1 * a + g.g1 * b) * ed[i];
    } else {
      const double r3 = r * r * r;
      sw[i] = (k_.k1 + k_.k2 * r3) * e[i];
      sw_rate[i] = (k_.k1 + 4.0 * k_.k2 * r3) * ed[i];
    }
  }
}

template <class Vec>
void SlidingModeController::Compute(const Vec& e, const Vec& ed, const Vec& qdd_ref, Vec& sw, Vec& sw_rate, Vec& v,
                                    Vec& s) const {
  const Gains& g = settings_.gains;
  SlidingSurface(e, ed, sw, sw_rate);
  s = ed + sw;
  v = qdd_ref - sw_rate;
  if (settings_.law == ControlLaw::kTimeSynchronized) {
    const double r2 = s.squaredNorm();
    if (r2 > 0.0) {
      // zeta2 sig^p2(s) + varrho2 sig^g2(s), as one scale times s.
      const double log_r = LogNorm(r2);
      v -= (g.zeta2 * SigPowerScale(log_r, g.p2) + g.varrho2 * SigPowerScale(log_r, g.g2)) * s;
    }
    return;
  }
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double r = std::abs(s[i]);
    if (r > 0.0) {
      v[i] -= (g.zeta2 * ElementwisePowerScale(r, g.p2) + g.varrho2 * ElementwisePowerScale(r, g.g2)) * s[i];
    }
  }
}

}  // namespace tstune
