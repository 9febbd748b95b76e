// The fourteen gains of the time-synchronized controller and observer, their admissible
// set, and what follows from them: k1, k2 (eq. 40) and the fixed-time bounds (eqs. 48, 54).
#pragma once

#include <array>
#include <string>

namespace tstune {

struct Gains {
  // Sliding surface: zeta1 sig^p1(e) + varrho1 sig^g1(e) outside the xi-ball.
  double zeta1 = 1.0, varrho1 = 0.2, p1 = 0.7, g1 = 1.2;
  // Reaching law: zeta2 sig^p2(s) + varrho2 sig^g2(s).
  double zeta2 = 4.0, varrho2 = 0.05, p2 = 0.7, g2 = 1.2;
  double xi = 0.01;  // radius of the singularity-avoiding ball [rad]
  // Observer: gamma1 (auxiliary system), gamma2 gamma3 (linear), gamma4 sig^beta (finite time).
  double gamma1 = 0.01, gamma2 = 5.0, gamma3 = 15.0, gamma4 = 150.0, beta = 0.9;
};

constexpr int kNumGains = 14;
// Names in a fixed order, the order of parameter vectors everywhere.
const std::array<const char*, kNumGains>& GainNames();
// The field called name, or nullptr for an unknown name.
double* GainByName(Gains* gains, const std::string& name);
double GainByName(const Gains& gains, const std::string& name);

// The admissible set of docs/equations.md#gains-and-constraints. On failure *error names the gain and the rule,
// e.g. "p1 = 1.2: must satisfy 0.5 < p1 < 1", and the function returns false.
bool ValidateGains(const Gains& gains, std::string* error);
// The rule for one gain as text ("0.5 < p1 < 1") and whether value satisfies it.
bool GainSatisfiesRule(const std::string& name, double value, std::string* rule);

// Coefficients of the polynomial surface inside the xi-ball (eq. 40): they make s_w and
// its Jacobian continuous at ||e|| = xi.
struct SwitchingCoefficients {
  double k1 = 0.0;  // [1/s]
  double k2 = 0.0;  // [1/(s rad^3)]
};
SwitchingCoefficients ComputeSwitchingCoefficients(const Gains& gains);

// Fixed-time certificates [s], independent of the initial state.
struct SettlingBounds {
  double reaching = 0.0;  // T1: s reaches 0 (eq. 48)
  double sliding = 0.0;   // T2: e reaches the xi-ball (eq. 54)
  double total() const { return reaching + sliding; }
};
SettlingBounds ComputeSettlingBounds(const Gains& gains);

// Observer settling time T_o [s] for an initial estimation error of norm x0 (V0 = x0^2).
double ObserverSettlingTime(const Gains& gains, double initial_error_norm);

}  // namespace tstune
