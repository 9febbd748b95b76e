// The gain tuner: an NLopt global stage (independent seeded islands in parallel), then a
// Ceres trust-region refinement from the global best with a parallel central-difference
// Jacobian. Options, then Tune, then a Summary (Ceres's shape).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "tstune/tuning/tuning_cost.h"
#include "tstune/optim/history.h"
#include "tstune/io/tuning_config.h"

namespace tstune {

struct TunerProgress {
  std::string stage;
  long evaluations = 0;  // so far in this stage (replayed ones included)
  long budget = 0;       // of this stage (local: an estimate)
  double best_cost = 0.0;
  double elapsed = 0.0;  // [s] in this stage
};

struct TunerOptions {
  TuningSettings settings;
  int threads = 2;                                   // simulations at once
  EvaluationLog* log = nullptr;                      // records, and replays on resume
  std::function<void(const TunerProgress&)> progress;  // called after each evaluation (serialised)
  const std::atomic<bool>* interrupt = nullptr;      // set to stop early (Ctrl-C)
};

struct StageSummary {
  std::string termination = "not run";
  long evaluations = 0;  // including replayed
  long replayed = 0;     // answered from the history
  double best_cost = std::numeric_limits<double>::infinity();
  double wall_time = 0.0;  // [s]
};

struct TunerSummary {
  StageSummary global, local;
  Eigen::VectorXd initial_z, best_z;
  CostEvaluation initial, best;  // at the baseline gains and at the result
  bool interrupted = false;
  std::string BriefReport() const;
};

// Minimises cost over its parameter space. Every evaluated point is inside the box, so
// every simulated gain set is admissible. Throws what the cost throws.
void Tune(const TunerOptions& options, const TuningProblem& cost, TunerSummary* summary);

// True when a is better than b: feasible before infeasible, then lower cost (or violation).
bool IsBetter(const CostEvaluation& a, const CostEvaluation& b);

}  // namespace tstune
