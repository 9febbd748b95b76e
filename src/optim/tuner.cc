#include "tstune/optim/tuner.h"

#include <algorithm>
#include <stdexcept>

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "optim/stages.h"

namespace tstune {

namespace {
// The local stage gets at most this fraction of the total budget: on the tuning costs
// measured (docs/tuner.md) the global stage's evaluations buy more.
constexpr double kLocalShareMax = 0.1;
}  // namespace

BudgetSplit SplitBudget(const TunerOptions& options, int dimension) {
  BudgetSplit split;
  const long after_start = std::max(0L, options.evaluations - 1);
  if (options.local) {
    // Roughly one Jacobian (2d + 1 points) and one trial step per iteration, and the
    // first-order multiplier sweep.
    const long wanted = static_cast<long>(options.local_iterations + 1) * (2 * dimension + 2);
    split.local = std::min(wanted, static_cast<long>(kLocalShareMax * static_cast<double>(after_start)));
    if (split.local < 2 * dimension + 1) split.local = 0;  // not even one Jacobian
  }
  // The global stage first gets its minimum; the polish stage what is beyond it, up to its share.
  const long beyond_global = after_start - split.local - static_cast<long>(options.polish_after_per_gain) * dimension;
  split.polish = std::max(
      0L, std::min(beyond_global, static_cast<long>(options.polish_share * static_cast<double>(after_start) + 1e-9)));
  split.global = after_start - split.local - split.polish;
  return split;
}

void Tune(const TunerOptions& options, const Problem& problem, TunerSummary* summary) {
  // A batch of no points would never spend the budget (the config refuses it: tuning.global.batch).
  if (options.surrogate_batch < 1) throw std::invalid_argument("Tune: surrogate_batch must be >= 1");
  Evaluator evaluator(problem, options);
  *summary = TunerSummary();

  // The start point: the reference every stage must beat.
  StageSummary initial_stage;
  summary->initial_z = problem.StartPoint();
  evaluator.BeginStage(Stage::kInitial, 1);
  summary->initial =
      evaluator.Run(Stage::kInitial, 0, 0, {summary->initial_z}, std::max(1, options.threads), &initial_stage).front();
  Incumbent best;
  best.Offer(summary->initial_z, summary->initial);

  const BudgetSplit budget = SplitBudget(options, problem.dimension());
  const ScreeningPlan screening = PlanScreening(options, problem, budget.global);
  ScreeningLeads leads;
  if (screening.problem) leads = RunScreeningStage(options, screening, &evaluator, summary, &best);
  summary->interrupted = options.interrupt && options.interrupt->load();
  if (!summary->interrupted) {
    evaluator.BeginStage(Stage::kGlobal, budget.global - screening.budget);
    // The time limit holds for the screening and the global stage together: the global
    // stage gets what the screening stage left (kept positive: 0 would mean no limit).
    constexpr double kNoTimeLeft = 1e-9;  // [s]
    const double time_limit =
        options.time_limit > 0.0 ? std::max(kNoTimeLeft, options.time_limit - summary->screen.wall_time) : 0.0;
    RunGlobalStage(options, problem, budget.global - screening.budget, time_limit, leads, &evaluator, summary, &best);
    summary->interrupted = options.interrupt && options.interrupt->load();
    if (summary->interrupted) summary->global.terminations = {{Termination::Reason::kInterrupted}};
    summary->global.best_cost = best.evaluation().cost;
    summary->global.wall_time = evaluator.StageElapsed();
  }

  if (budget.polish > 0 && !summary->interrupted) {
    RunPolishStage(options, problem, budget.polish, &evaluator, summary, &best);
    summary->interrupted = options.interrupt && options.interrupt->load();
  }
  if (budget.local > 0 && !summary->interrupted) {
    RunLocalStage(options, problem, budget.local, &evaluator, summary, &best);
  }
  summary->best_z = best.z();
  summary->best = best.evaluation();
}

}  // namespace tstune
