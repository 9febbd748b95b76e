// The local stage's evaluations: points (clamped into the box) with or without their
// central-difference probes, under the history keys local/0/0, 1, 2, ... in the order
// they are asked for. Points already evaluated are not evaluated again: each round of
// the augmented Lagrangian starts where the last one ended, the first where the
// multiplier estimate swept, and a Jacobian at a point just evaluated alone (an accepted
// step) only needs its probes. Keeps the stage's best point. Never makes more than its
// budget of evaluations: a request that would pass it throws LocalBudgetSpent instead.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "optim/probe_set.h"
#include "tstune/optim/problem.h"

namespace tstune {

// Thrown when an evaluation request would pass the local stage's budget.
struct LocalBudgetSpent {};

class LocalEvaluations {
 public:
  // fd_step: the probe distance as a fraction of each box width; budget: the most
  // evaluations this stage may make.
  LocalEvaluations(const Problem& problem, Evaluator* evaluator, StageSummary* summary, double fd_step, int threads,
                   long budget);

  // The evaluations at z (clamped into the box) and, with probes, at its probes.
  ProbedEvaluations Evaluate(const Eigen::VectorXd& z, bool with_probes);
  // The evaluation of z (clamped) where it was evaluated as a centre (not as a probe), or nullptr.
  const Evaluation* FindCentre(const Eigen::VectorXd& z) const;
  const Incumbent& best() const { return best_; }
  // True once a request was refused for the budget.
  bool budget_spent() const { return budget_spent_; }

 private:
  Evaluator* evaluator_;
  StageSummary* summary_;
  int threads_;
  Eigen::VectorXd lo_, hi_, step_;
  long budget_;
  bool budget_spent_ = false;
  long count_ = 0;  // the next history index
  std::vector<std::pair<Eigen::VectorXd, Evaluation>> centres_;
  bool has_last_sweep_ = false;
  ProbedEvaluations last_sweep_;  // the last evaluation with probes
  Incumbent best_;
};

}  // namespace tstune
