#include "optim/local_residuals.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace tstune {

LocalResiduals::LocalResiduals(const Problem& problem, LocalEvaluations* evaluations, const LocalView* view,
                               double penalty)
    : evaluations_(evaluations),
      view_(view),
      dimension_(problem.dimension()),
      problem_residuals_(problem.num_residuals()),
      constraints_(problem.num_constraints()),
      multipliers_(Eigen::VectorXd::Zero(constraints_)),
      penalty_(penalty) {
  set_num_residuals(problem_residuals_ + constraints_);
  mutable_parameter_block_sizes()->push_back(dimension_);
}

void LocalResiduals::SetLagrangian(const Eigen::VectorXd& multipliers, double penalty) {
  multipliers_ = multipliers;
  penalty_ = penalty;
}

bool LocalResiduals::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (error_) return false;
  try {
    return EvaluateOrThrow(parameters, residuals, jacobians);
  } catch (const LocalBudgetSpent&) {
    return false;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

bool LocalResiduals::EvaluateOrThrow(double const* const* parameters, double* residuals, double** jacobians) const {
  const int d = dimension_;
  const int m = num_residuals();
  const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(parameters[0], d);
  const bool jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  const ProbedEvaluations sweep = evaluations_->Evaluate(z, jacobian);
  Fill(sweep.centre(), residuals);
  if (!jacobian) return true;
  std::vector<double> rp(m), rm(m);
  for (int i = 0; i < d; ++i) {
    Fill(sweep.plus(i), rp.data());
    Fill(sweep.minus(i), rm.data());
    for (int r = 0; r < m; ++r) jacobians[0][r * d + i] = sweep.probes.Slope(i, rp[r] - rm[r]);
  }
  return true;
}

void LocalResiduals::Fill(const Evaluation& e, double* r) const {
  const std::vector<double>& residuals = view_->Residuals(e);
  assert(static_cast<int>(residuals.size()) == problem_residuals_ &&
         static_cast<int>(e.constraints.size()) == constraints_);
  std::copy(residuals.begin(), residuals.end(), r);
  // Hard constraints enter through the augmented Lagrangian (Ceres has only bounds).
  const double root = std::sqrt(penalty_);
  for (int c = 0; c < constraints_; ++c) {
    const double shifted = view_->Constraint(e, c) + kConstraintMargin + multipliers_[c] / penalty_;
    r[problem_residuals_ + c] = root * std::max(0.0, shifted);
  }
}

}  // namespace tstune
