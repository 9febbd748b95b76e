// The sliding-mode control law (equations.md, "Controller", paper eqs. 38-44):
//   s = e' + s_w(e),  tau = M (qd'' - s_w' - zeta2 sig^p2(s) - varrho2 sig^g2(s)) + C q' + G - d_hat
// This class computes the acceleration-level part v = qd'' - s_w' - ...; the simulator
// adds the model terms and the observer's d_hat, so the law knows no dynamics.
#pragma once

#include <string>

#include <Eigen/Core>

#include "tstune/gains.h"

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
  // tracking error e (n) [rad] and its rate ed (n) [rad/s].
  void SlidingSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                      const Eigen::Ref<const Eigen::VectorXd>& ed, Eigen::Ref<Eigen::VectorXd> sw,
                      Eigen::Ref<Eigen::VectorXd> sw_rate) const;

  // The commanded acceleration v (n) [rad/s^2] and the sliding variable s (n) [rad/s], given
  // e, ed and the reference acceleration qdd_ref (n) [rad/s^2]. sw, sw_rate are scratch (n).
  void Compute(const Eigen::Ref<const Eigen::VectorXd>& e,
               const Eigen::Ref<const Eigen::VectorXd>& ed,
               const Eigen::Ref<const Eigen::VectorXd>& qdd_ref, Eigen::Ref<Eigen::VectorXd> sw,
               Eigen::Ref<Eigen::VectorXd> sw_rate, Eigen::Ref<Eigen::VectorXd> v,
               Eigen::Ref<Eigen::VectorXd> s) const;

 private:
  void VectorSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                     const Eigen::Ref<const Eigen::VectorXd>& ed, Eigen::Ref<Eigen::VectorXd> sw,
                     Eigen::Ref<Eigen::VectorXd> sw_rate) const;
  void ElementwiseSurface(const Eigen::Ref<const Eigen::VectorXd>& e,
                          const Eigen::Ref<const Eigen::VectorXd>& ed,
                          Eigen::Ref<Eigen::VectorXd> sw, Eigen::Ref<Eigen::VectorXd> sw_rate) const;

  ControllerSettings settings_;
  SwitchingCoefficients k_;
};

}  // namespace tstune
