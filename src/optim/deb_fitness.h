// Deb's feasibility rules as one number, for population algorithms that only compare
// fitness values: a feasible point's fitness is its cost, an infeasible one's lies above
// every feasible cost and rises with its violation. Any two evaluations then compare as
// IsBetter (problem.h) compares them: feasible before infeasible, the lower violation
// among infeasible ones, the lower cost among feasible ones. Stateless, so a replayed
// history ranks exactly as the live run did. Costs above kDebCostCeiling compare as
// equal (the tuning cost stays below a few thousand: failure_penalty * 2).
#pragma once

#include <algorithm>

#include "tstune/optim/problem.h"

namespace tstune {

// At 1e9 a double still resolves 1.2e-7: finer than any violation that matters.
constexpr double kDebCostCeiling = 1e9;

inline double DebFitness(const Evaluation& e) {
  if (e.feasible()) return std::min(e.cost, kDebCostCeiling);
  return 2.0 * kDebCostCeiling + std::min(e.violation(), kDebCostCeiling);
}

}  // namespace tstune
