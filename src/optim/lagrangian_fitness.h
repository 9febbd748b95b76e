// An augmented-Lagrangian fitness for CMA-ES (after Atamna, Auger and Hansen, "Augmented
// Lagrangian constraint handling for CMA-ES", GECCO 2016, simplified): for constraints
// g_i <= 0, multipliers lambda_i >= 0 and penalties omega_i > 0,
//   h(x) = f(x) + sum_i { lambda_i g_i + omega_i g_i^2 / 2   if lambda_i + omega_i g_i >= 0
//                        { -lambda_i^2 / (2 omega_i)          otherwise.
// Unlike Deb's rules, h is continuous across the limit, so that CMA-ES can move along an
// active constraint instead of shrinking its step against it. After each generation the
// multipliers follow the generation's best point x*: lambda_i <- max(0, lambda_i +
// omega_i g_i(x*)), and omega_i doubles while x* violates constraint i (at most 1e6) and
// shrinks by 10 % while it holds it. The state depends on the evaluations alone, so a
// replayed history ranks as the live run did.
#pragma once

#include <algorithm>
#include <vector>

#include "tstune/optim/problem.h"

namespace tstune {

class LagrangianFitness {
 public:
  explicit LagrangianFitness(int constraints) : multipliers_(constraints, 0.0), penalties_(constraints, 1.0) {}

  double operator()(const Evaluation& e) const {
    double h = e.cost;
    for (size_t i = 0; i < multipliers_.size(); ++i) {
      const double g = e.constraints[i], lambda = multipliers_[i], omega = penalties_[i];
      h += lambda + omega * g >= 0.0 ? lambda * g + 0.5 * omega * g * g : -0.5 * lambda * lambda / omega;
    }
    return h;
  }

  // The update after a generation whose best point (by this fitness) evaluated as best.
  void Update(const Evaluation& best) {
    for (size_t i = 0; i < multipliers_.size(); ++i) {
      const double g = best.constraints[i];
      multipliers_[i] = std::max(0.0, multipliers_[i] + penalties_[i] * g);
      penalties_[i] =
          g > 0.0 ? std::min(kMaximumPenalty, 2.0 * penalties_[i]) : std::max(kMinimumPenalty, 0.9 * penalties_[i]);
    }
  }

  const std::vector<double>& multipliers() const { return multipliers_; }

 private:
  static constexpr double kMaximumPenalty = 1e6;
  static constexpr double kMinimumPenalty = 1e-3;
  std::vector<double> multipliers_, penalties_;
};

}  // namespace tstune
