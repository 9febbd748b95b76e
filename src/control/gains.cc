#include "tstune/control/gains.h"

#include <cmath>
#include <sstream>

namespace tstune {

const std::array<const char*, kNumGains>& GainNames() {
  static const std::array<const char*, kNumGains> names = {"zeta1",  "zeta2",  "varrho1", "varrho2", "p1",
                                                           "p2",     "g1",     "g2",      "xi",      "gamma1",
                                                           "gamma2", "gamma3", "gamma4",  "beta"};
  return names;
}

namespace {
const double* Field(const Gains& g, const std::string& name) {
  if (name == "zeta1") return &g.zeta1;
  if (name == "zeta2") return &g.zeta2;
  if (name == "varrho1") return &g.varrho1;
  if (name == "varrho2") return &g.varrho2;
  if (name == "p1") return &g.p1;
  if (name == "p2") return &g.p2;
  if (name == "g1") return &g.g1;
  if (name == "g2") return &g.g2;
  if (name == "xi") return &g.xi;
  if (name == "gamma1") return &g.gamma1;
  if (name == "gamma2") return &g.gamma2;
  if (name == "gamma3") return &g.gamma3;
  if (name == "gamma4") return &g.gamma4;
  if (name == "beta") return &g.beta;
  return nullptr;
}
}  // namespace

double* GainByName(Gains* gains, const std::string& name) { return const_cast<double*>(Field(*gains, name)); }

double GainByName(const Gains& gains, const std::string& name) {
  const double* field = Field(gains, name);
  return field ? *field : std::nan("");
}

bool GainSatisfiesRule(const std::string& name, double v, std::string* rule) {
  auto open = [&](double lo, double hi) {
    *rule = (std::ostringstream() << lo << " < " << name << " < " << hi).str();
    return v > lo && v < hi;
  };
  auto above = [&](double lo) {
    *rule = (std::ostringstream() << name << " > " << lo).str();
    return v > lo;
  };
  if (!std::isfinite(v)) {
    *rule = name + " finite";
    return false;
  }
  if (name == "p1") return open(0.5, 1.0);
  if (name == "g1") return open(1.0, 4.0);
  if (name == "p2" || name == "beta") return open(0.0, 1.0);
  if (name == "g2") return above(1.0);
  return above(0.0);
}

bool ValidateGains(const Gains& gains, std::string* error) {
  for (const char* name : GainNames()) {
    const double v = GainByName(gains, name);
    std::string rule;
    if (!GainSatisfiesRule(name, v, &rule)) {
      std::ostringstream msg;
      msg << name << " = " << v << ": must satisfy " << rule;
      *error = msg.str();
      return false;
    }
  }
  return true;
}

SwitchingCoefficients ComputeSwitchingCoefficients(const Gains& g) {
  SwitchingCoefficients k;
  k.k1 = (g.zeta1 * (4.0 - g.p1) * std::pow(g.xi, g.p1 - 1.0) + g.varrho1 * (4.0 - g.g1) * std::pow(g.xi, g.g1 - 1.0)) /
         3.0;
  k.k2 = (g.zeta1 * (g.p1 - 1.0) * std::pow(g.xi, g.p1 - 4.0) + g.varrho1 * (g.g1 - 1.0) * std::pow(g.xi, g.g1 - 4.0)) /
         3.0;
  return k;
}

SettlingBounds ComputeSettlingBounds(const Gains& g) {
  SettlingBounds b;
  b.reaching = std::pow(2.0, (1.0 - g.p2) / 2.0) / (g.zeta2 * (1.0 - g.p2)) +
               std::pow(2.0, (1.0 - g.g2) / 2.0) / (g.varrho2 * (g.g2 - 1.0));
  b.sliding = std::pow(2.0, (1.0 - g.p1) / 2.0) / (g.zeta1 * (1.0 - g.p1)) +
              std::pow(2.0, (1.0 - g.g1) / 2.0) / (g.varrho1 * (g.g1 - 1.0));
  return b;
}

double ObserverSettlingTime(const Gains& g, double initial_error_norm) {
  const double linear = g.gamma2 * g.gamma3;
  const double v0 = initial_error_norm * initial_error_norm;
  return std::log((linear * std::pow(v0, (1.0 - g.beta) / 2.0) + g.gamma4) / g.gamma4) / (linear * (1.0 - g.beta));
}

}  // namespace tstune
