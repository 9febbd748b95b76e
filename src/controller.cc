#include "tstune/controller.h"

#include <cmath>

#include "tstune/sig_power.h"

namespace tstune {

const char* ControlLawToString(ControlLaw law) {
  return law == ControlLaw::kTimeSynchronized ? "time_synchronized" : "elementwise";
}

bool StringToControlLaw(const std::string& name, ControlLaw* law) {
  if (name == "time_synchronized") { *law = ControlLaw::kTimeSynchronized; return true; }
  if (name == "elementwise") { *law = ControlLaw::kElementwise; return true; }
  return false;
}

SlidingModeController::SlidingModeController(const ControllerSettings& settings)
    : settings_(settings), k_(ComputeSwitchingCoefficients(settings.gains)) {}

void SlidingModeController::SlidingSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                                           const Eigen::Ref<const Eigen::VectorXd>& ed,
                                           Eigen::Ref<Eigen::VectorXd> sw,
                                           Eigen::Ref<Eigen::VectorXd> sw_rate) const {
  if (settings_.law == ControlLaw::kTimeSynchronized) {
    VectorSurface(e, ed, sw, sw_rate);
  } else {
    ElementwiseSurface(e, ed, sw, sw_rate);
  }
}

void SlidingModeController::VectorSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                                          const Eigen::Ref<const Eigen::VectorXd>& ed,
                                          Eigen::Ref<Eigen::VectorXd> sw,
                                          Eigen::Ref<Eigen::VectorXd> sw_rate) const {
  const Gains& g = settings_.gains;
  const double r = e.norm();
  const double radial = e.dot(ed);  // e^T e'
  if (r > g.xi) {
    const double log_r = std::log(r);  // one log, two exps: cheaper than two pows
    const double a = g.zeta1 * std::exp((g.p1 - 1.0) * log_r);
    const double b = g.varrho1 * std::exp((g.g1 - 1.0) * log_r);
    const double rho2 = a + b;
    const double rho1 = ((g.p1 - 1.0) * a + (g.g1 - 1.0) * b) / (r * r);
    sw = rho2 * e;
    sw_rate = (rho1 * radial) * e + rho2 * ed;
  } else {
    // Polynomial surface: no ||e||^(p1-3) near e = 0 (singularity avoidance).
    const double r3 = r * r * r;
    sw = (k_.k1 + k_.k2 * r3) * e;
    sw_rate = (3.0 * k_.k2 * r * radial) * e + (k_.k1 + k_.k2 * r3) * ed;
  }
}

void SlidingModeController::ElementwiseSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                                               const Eigen::Ref<const Eigen::VectorXd>& ed,
                                               Eigen::Ref<Eigen::VectorXd> sw,
                                               Eigen::Ref<Eigen::VectorXd> sw_rate) const {
  const Gains& g = settings_.gains;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double r = std::abs(e[i]);
    if (r > g.xi) {
      const double a = g.zeta1 * std::pow(r, g.p1 - 1.0);
      const double b = g.varrho1 * std::pow(r, g.g1 - 1.0);
      sw[i] = (a + b) * e[i];
      sw_rate[i] = (g.p1 * a + g.g1 * b) * ed[i];
    } else {
      const double r3 = r * r * r;
      sw[i] = (k_.k1 + k_.k2 * r3) * e[i];
      sw_rate[i] = (k_.k1 + 4.0 * k_.k2 * r3) * ed[i];
    }
  }
}

void SlidingModeController::Compute(const Eigen::Ref<const Eigen::VectorXd>& e,
                                    const Eigen::Ref<const Eigen::VectorXd>& ed,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdd_ref,
                                    Eigen::Ref<Eigen::VectorXd> sw,
                                    Eigen::Ref<Eigen::VectorXd> sw_rate,
                                    Eigen::Ref<Eigen::VectorXd> v,
                                    Eigen::Ref<Eigen::VectorXd> s) const {
  const Gains& g = settings_.gains;
  SlidingSurface(e, ed, sw, sw_rate);
  s = ed + sw;
  v = qdd_ref - sw_rate;
  if (settings_.law == ControlLaw::kTimeSynchronized) {
    const double r = s.norm();
    if (r > 0.0) {
      const double log_r = std::log(r);
      v -= (g.zeta2 * std::exp((g.p2 - 1.0) * log_r) + g.varrho2 * std::exp((g.g2 - 1.0) * log_r)) * s;
    }
  } else {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double r = std::abs(s[i]);
      if (r > 0.0) v[i] -= (g.zeta2 * std::pow(r, g.p2 - 1.0) + g.varrho2 * std::pow(r, g.g2 - 1.0)) * s[i];
    }
  }
}

}  // namespace tstune
