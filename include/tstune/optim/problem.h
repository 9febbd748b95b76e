// What the optimizers minimise, in pagmo's `problem` shape: a box, a start point, and a
// batch fitness that returns for each point its cost, its inequality constraints
// g_i <= 0 and its least-squares residuals (0.5 |r|^2 = cost). The optimizers know
// nothing else of a problem; what a point means (gains, cost terms) stays with the
// problem, which also writes and reads its part of each history.jsonl record.
#pragma once

#include <any>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tstune/optim/record.h"

namespace tstune {

// One evaluation of a problem at a point.
struct Evaluation {
  double cost = 0.0;                // finite
  std::vector<double> constraints;  // g_i <= 0 is satisfied; num_constraints() of them
  std::vector<double> residuals;    // 0.5 |r|^2 = cost; num_residuals() of them
  // Smooth stand-ins for residuals and constraints, as many of each, for the local stage's
  // model (Problem::has_smooth_residuals); empty when the problem has none. They
  // approximate, not equal, the exact ones: no point is ranked by them.
  std::vector<double> smooth_residuals;
  std::vector<double> smooth_constraints;
  // Problem-specific, opaque to the optimizers (the tuning cost keeps its CostEvaluation
  // here: terms, per-scenario terms, failures), carried through to the caller.
  std::any detail;
  bool feasible() const { return violation() == 0.0; }
  double violation() const;  // sum of max(0, g_i)
};

// True when a is better than b: feasible before infeasible, then the lower violation
// (both infeasible) or the lower cost (both feasible). A tie is not better.
bool IsBetter(const Evaluation& a, const Evaluation& b);

class Problem {
 public:
  virtual ~Problem() = default;

  // The box; every point the optimizers evaluate lies inside it.
  virtual Eigen::VectorXd LowerBounds() const = 0;
  virtual Eigen::VectorXd UpperBounds() const = 0;
  int dimension() const { return static_cast<int>(LowerBounds().size()); }
  // Where the search starts (island 0 of the global stage; the reference to beat). Inside the box.
  virtual Eigen::VectorXd StartPoint() const = 0;
  virtual int num_constraints() const = 0;
  virtual int num_residuals() const = 0;
  // True when every evaluation carries smooth_residuals and smooth_constraints.
  virtual bool has_smooth_residuals() const { return false; }

  // The evaluation of each point; `threads` may work at once. Never returns a NaN cost.
  virtual std::vector<Evaluation> EvaluateBatch(const std::vector<Eigen::VectorXd>& points, int threads) const = 0;

  // A cheaper stand-in over the same box whose cost ranks points much as this one's does
  // (the tuning cost at a coarser integration step), searched by the tuner's
  // screening stage; nullptr (the default) when there is none. Sets *cost_ratio to what
  // one of its evaluations costs in evaluations of this problem (in (0, 1)).
  virtual std::unique_ptr<Problem> Screening(double* cost_ratio) const {
    (void)cost_ratio;
    return nullptr;
  }

  // The history's hooks (tstune/optim/evaluation_store.h). Describe gives the problem's
  // fields of a point's record; Restore reads an evaluation back from them (throwing
  // RecordError when a field is missing, HistoryMismatch when they are of another
  // problem). The defaults write and read "cost", "constraints" and "residuals" (and
  // "smooth_residuals", "smooth_constraints" where an evaluation has them).
  virtual RecordFields Describe(const Eigen::VectorXd& z, const Evaluation& evaluation) const;
  virtual Evaluation Restore(const RecordFields& record) const;
};

}  // namespace tstune
