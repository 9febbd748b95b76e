// Local stage: Ceres on the residuals (0.5 |r|^2 = cost, or their smooth stand-ins:
// local_view.h), central differences in
// parallel, constraints through an augmented Lagrangian whose multipliers move between
// rounds of a few Ceres iterations.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "optim/local_evaluations.h"
#include "optim/local_residuals.h"
#include "optim/multipliers.h"
#include "optim/stages.h"

namespace tstune {
namespace {

// Between Ceres solves the multipliers move, lambda <- max(0, lambda + mu (g + margin)),
// and mu grows tenfold when the violation did not shrink to a quarter.
constexpr double kInitialPenalty = 100.0;
constexpr double kMaximumPenalty = 1e6;
constexpr int kIterationsPerRound = 5;           // Ceres iterations between multiplier updates
constexpr double kSmallestCarriedRadius = 1e-3;  // below it a round starts from Ceres's default

ceres::Solver::Options SolverOptions() {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  // With bounds Ceres follows a projected step by a line search that needs a Jacobian
  // (2d + 1 simulations) per trial; the box projection alone is enough here.
  solver.max_num_line_search_step_size_iterations = 0;
  solver.num_threads = 1;  // parallelism is inside the residual's finite differences
  // The iteration budget is the limit: Ceres's default tolerances would stop the small
  // steps of a nearly converged round early.
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

// The multipliers and the penalty of the augmented Lagrangian, and their updates.
struct Lagrangian {
  Eigen::VectorXd multipliers;
  double penalty = kInitialPenalty;
  double previous_violation = std::numeric_limits<double>::infinity();

  // lambda <- max(0, lambda + mu (g + margin)) at the round's result; returns the largest
  // relative move of a multiplier, and the largest g + margin in *violation.
  double MoveMultipliers(const LocalView& view, const Evaluation& at_result, double* violation) {
    double moved = 0.0;
    *violation = 0.0;
    for (int c = 0; c < multipliers.size(); ++c) {
      const double g = view.Constraint(at_result, c) + kConstraintMargin;
      const double updated = std::max(0.0, multipliers[c] + penalty * g);
      moved = std::max(moved, std::abs(updated - multipliers[c]) / (1.0 + multipliers[c]));
      multipliers[c] = updated;
      *violation = std::max(*violation, g);
    }
    return moved;
  }
  // mu grows tenfold when the violation did not shrink to a quarter; true when it grew.
  bool UpdatePenalty(double violation) {
    const double previous_penalty = penalty;
    if (violation > 0.25 * previous_violation) penalty = std::min(kMaximumPenalty, 10.0 * penalty);
    previous_violation = violation;
    return penalty != previous_penalty;
  }
};

// The rounds of Ceres solves (one without constraints) within the iteration budget.
// Returns the number of rounds; *last is the last round's summary.
int SolveInRounds(const TunerOptions& options, int constraints, Lagrangian* lagrangian, LocalResiduals* residuals,
                  const LocalView& view, const LocalEvaluations& evaluations, ceres::Problem* problem,
                  Eigen::VectorXd* z, ceres::Solver::Options* solver, ceres::Solver::Summary* last) {
  int iterations_left = options.local_iterations;
  const double default_radius = solver->initial_trust_region_radius;
  int rounds = 0;
  while (iterations_left > 0) {
    residuals->SetLagrangian(lagrangian->multipliers, lagrangian->penalty);
    solver->max_num_iterations = constraints > 0 ? std::min(iterations_left, kIterationsPerRound) : iterations_left;
    *last = ceres::Solver::Summary();
    ceres::Solve(*solver, problem, last);
    ++rounds;
    if (residuals->error()) std::rethrow_exception(residuals->error());
    if (options.interrupt && options.interrupt->load()) break;
    if (residuals->budget_spent()) break;
    // Iteration 0 (the start) counts as a successful step in Ceres's summary, not here.
    const int used = last->iterations.empty() ? 1 : last->iterations.back().iteration;
    iterations_left -= std::max(1, used);
    if (constraints == 0) break;
    // The multiplier update needs g at the round's result, which its last evaluations hold.
    const Evaluation* at_result = evaluations.FindCentre(*z);
    if (!at_result) break;  // not evaluated as a centre: nothing sound to update from
    double violation = 0.0;
    const double moved = lagrangian->MoveMultipliers(view, *at_result, &violation);
    // Converged with multipliers that no longer move: another round would repeat this one.
    if (last->termination_type == ceres::CONVERGENCE && moved < 1e-9) break;
    const bool steeper = lagrangian->UpdatePenalty(violation);
    // The next round goes on with the trust region this one ended with: restarting from
    // Ceres's default would spend its first steps shrinking it again. Not after a failed
    // round, a collapsed radius or a steeper penalty: those start over.
    const double radius = last->iterations.empty() ? 0.0 : last->iterations.back().trust_region_radius;
    const bool carry = last->termination_type != ceres::FAILURE && !steeper && radius >= kSmallestCarriedRadius;
    solver->initial_trust_region_radius = carry ? std::min(radius, solver->max_trust_region_radius) : default_radius;
  }
  return rounds;
}

}  // namespace

void RunLocalStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                   TunerSummary* summary, Incumbent* best) {
  const int d = problem.dimension();
  const int constraints = problem.num_constraints();
  evaluator->BeginStage(Stage::kLocal, budget);
  const Eigen::VectorXd lo = problem.LowerBounds(), hi = problem.UpperBounds();
  Eigen::VectorXd z = best->z().cwiseMax(lo).cwiseMin(hi);  // a start Ceres accepts as feasible
  LocalEvaluations evaluations(problem, evaluator, &summary->local, options.fd_step, std::max(1, options.threads),
                               budget);
  LocalView view(problem, options.local_smooth);
  auto* residuals = new LocalResiduals(problem, &evaluations, &view, kInitialPenalty);
  ceres::Problem ceres_problem;  // owns residuals
  ceres_problem.AddResidualBlock(residuals, nullptr, z.data());
  for (int i = 0; i < d; ++i) {
    ceres_problem.SetParameterLowerBound(z.data(), i, lo[i]);
    ceres_problem.SetParameterUpperBound(z.data(), i, hi[i]);
  }
  ceres::Solver::Options solver = SolverOptions();
  StopCallback stop(options.interrupt, residuals);
  solver.callbacks.push_back(&stop);

  Lagrangian lagrangian;
  ceres::Solver::Summary last;
  int rounds = 0;
  try {
    lagrangian.multipliers = Eigen::VectorXd::Zero(0);
    if (constraints > 0) {
      const ProbedEvaluations start = evaluations.Evaluate(z, /*with_probes=*/true);
      view.AnchorAt(start.centre());
      // At most a 5 % shift of the hinge (lambda / mu): an estimate, not a certainty.
      lagrangian.multipliers = FirstOrderMultipliers(start, view, 0.05 * kInitialPenalty);
    }
    rounds = SolveInRounds(options, constraints, &lagrangian, residuals, view, evaluations, &ceres_problem, &z, &solver,
                           &last);
  } catch (const LocalBudgetSpent&) {
    // The multiplier sweep alone did not fit: nothing left to refine with.
  }

  summary->interrupted = options.interrupt && options.interrupt->load();
  Termination termination;
  if (summary->interrupted) {
    termination.reason = Termination::Reason::kInterrupted;
  } else if (evaluations.budget_spent()) {
    termination.reason = Termination::Reason::kBudgetReached;
    termination.rounds = rounds;
  } else {
    termination.reason = Termination::Reason::kSolver;
    termination.detail = ceres::TerminationTypeToString(last.termination_type) + std::string(": ") + last.message;
    if (constraints > 0) termination.rounds = rounds;
  }
  summary->local.terminations = {termination};
  best->Offer(evaluations.best());
  summary->local.best_cost =
      evaluations.best().empty() ? best->evaluation().cost : evaluations.best().evaluation().cost;
  summary->local.wall_time = evaluator->StageElapsed();
}

}  // namespace tstune
