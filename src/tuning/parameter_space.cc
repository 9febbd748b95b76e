#include "tstune/tuning/parameter_space.h"

#include <cmath>

namespace tstune {

ParameterSpace::ParameterSpace(std::vector<TunedParameter> parameters, const Gains& base)
    : parameters_(std::move(parameters)), base_(base) {}

std::vector<TunedParameter> ParameterSpace::DefaultParameters() {
  using S = ParameterScale;
  // Strict inequalities of the admissible set are kept with a margin of 0.02.
  return {{"zeta1", 0.05, 50.0, S::kLog},    {"zeta2", 0.1, 100.0, S::kLog},  {"varrho1", 0.01, 20.0, S::kLog},
          {"varrho2", 0.005, 20.0, S::kLog}, {"p1", 0.52, 0.98, S::kLinear},  {"p2", 0.05, 0.95, S::kLinear},
          {"g1", 1.02, 3.0, S::kLinear},     {"g2", 1.02, 3.0, S::kLinear},   {"xi", 1e-4, 0.1, S::kLog},
          {"gamma1", 1e-3, 10.0, S::kLog},   {"gamma2", 0.1, 100.0, S::kLog}, {"gamma3", 0.1, 100.0, S::kLog},
          {"gamma4", 1.0, 1000.0, S::kLog},  {"beta", 0.05, 0.95, S::kLinear}};
}

namespace {
double ToZ(const TunedParameter& p, double gain) { return p.scale == ParameterScale::kLog ? std::log10(gain) : gain; }
double FromZ(const TunedParameter& p, double z) { return p.scale == ParameterScale::kLog ? std::pow(10.0, z) : z; }
}  // namespace

Eigen::VectorXd ParameterSpace::LowerBounds() const {
  Eigen::VectorXd lo(dimension());
  for (int i = 0; i < dimension(); ++i) lo[i] = ToZ(parameters_[i], parameters_[i].lower);
  return lo;
}

Eigen::VectorXd ParameterSpace::UpperBounds() const {
  Eigen::VectorXd hi(dimension());
  for (int i = 0; i < dimension(); ++i) hi[i] = ToZ(parameters_[i], parameters_[i].upper);
  return hi;
}

Eigen::VectorXd ParameterSpace::Clamp(const Eigen::VectorXd& z) const {
  return z.cwiseMax(LowerBounds()).cwiseMin(UpperBounds());
}

Gains ParameterSpace::ToGains(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd clamped = Clamp(z);
  Gains g = base_;
  for (int i = 0; i < dimension(); ++i) {
    const TunedParameter& p = parameters_[i];
    // Clamp again on the gain: 10^(log10 x) may round past a bound.
    *GainByName(&g, p.name) = std::min(p.upper, std::max(p.lower, FromZ(p, clamped[i])));
  }
  return g;
}

Eigen::VectorXd ParameterSpace::FromGains(const Gains& gains) const {
  Eigen::VectorXd z(dimension());
  for (int i = 0; i < dimension(); ++i) z[i] = ToZ(parameters_[i], GainByName(gains, parameters_[i].name));
  return Clamp(z);
}

}  // namespace tstune
