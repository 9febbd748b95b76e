// The local stage's residuals for Ceres: the problem's residuals (0.5 |r|^2 = cost), or
// their smooth stand-ins (LocalView), followed by one augmented-Lagrangian hinge per
// constraint, with a central-difference Jacobian whose probes are evaluated in one
// parallel batch.
#pragma once

#include <ceres/ceres.h>

#include <exception>

#include <Eigen/Core>

#include "optim/local_evaluations.h"
#include "optim/local_view.h"
#include "tstune/optim/problem.h"

namespace tstune {

// Constraints are g = value / limit - 1 <= 0, held at g <= -margin in the local stage so
// that iterates converging onto the limit from either side land feasible (1e-4 is 0.01 %
// of the limit).
constexpr double kConstraintMargin = 1e-4;

// The augmented Lagrangian (Powell-Hestenes-Rockafellar, for inequalities): each
// constraint adds the residual sqrt(mu) max(0, g + margin + lambda/mu), i.e.
// (mu/2) max(0, g + margin + lambda/mu)^2 to the cost. With lambda near its optimum, the
// constrained minimiser lies where the hinge is smooth and mu need not be steep, which a
// plain penalty cannot offer: along an active limit it made Levenberg-Marquardt crawl.
class LocalResiduals : public ceres::CostFunction {
 public:
  // view outlives this.
  LocalResiduals(const Problem& problem, LocalEvaluations* evaluations, const LocalView* view, double penalty);

  // The multipliers (one per constraint, >= 0) and the penalty mu > 0.
  void SetLagrangian(const Eigen::VectorXd& multipliers, double penalty);

  // Exceptions must not cross Ceres: keep the first, fail this evaluation, and let the
  // iteration callback abort; the local stage rethrows it after Solve. A request past the
  // budget fails the evaluation too, and the callback stops Ceres.
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  std::exception_ptr error() const { return error_; }
  bool budget_spent() const { return evaluations_->budget_spent(); }

 private:
  bool EvaluateOrThrow(double const* const* parameters, double* residuals, double** jacobians) const;
  void Fill(const Evaluation& e, double* r) const;

  LocalEvaluations* evaluations_;
  const LocalView* view_;
  int dimension_, problem_residuals_, constraints_;
  Eigen::VectorXd multipliers_;
  double penalty_;
  mutable std::exception_ptr error_;
};

// Stops Ceres on Ctrl-C, once the residuals have caught an exception, or once the budget
// is spent.
class StopCallback : public ceres::IterationCallback {
 public:
  StopCallback(const std::atomic<bool>* flag, const LocalResiduals* residuals) : flag_(flag), residuals_(residuals) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const bool stop = (flag_ && flag_->load()) || residuals_->error() || residuals_->budget_spent();
    return stop ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
  const LocalResiduals* residuals_;
};

}  // namespace tstune
