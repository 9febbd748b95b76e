#include "tstune/optim/tuner.h"

#include <algorithm>
#include <sstream>

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "optim/stages.h"

namespace tstune {

void Tune(const TunerOptions& options, const Problem& problem, TunerSummary* summary) {
  Evaluator evaluator(problem, options);
  *summary = TunerSummary();

  // The start point: the reference every stage must beat.
  StageSummary initial_stage;
  summary->initial_z = problem.StartPoint();
  evaluator.BeginStage("initial", 1);
  summary->initial =
      evaluator.Run("initial", 0, 0, {summary->initial_z}, std::max(1, options.threads), &initial_stage).front();
  Incumbent best;
  best.Offer(summary->initial_z, summary->initial);

  evaluator.BeginStage("global", options.evaluations);
  RunGlobalStage(options, problem, &evaluator, summary, &best);
  summary->interrupted = options.interrupt && options.interrupt->load();
  if (summary->interrupted) summary->global.termination = "interrupted";
  summary->global.best_cost = best.evaluation().cost;
  summary->global.wall_time = evaluator.StageElapsed();

  if (options.local && !summary->interrupted) RunLocalStage(options, problem, &evaluator, summary, &best);
  summary->best_z = best.z();
  summary->best = best.evaluation();
}

std::string TunerSummary::BriefReport() const {
  std::ostringstream out;
  out << "baseline cost " << initial.cost << "; global: " << global.evaluations << " evaluations, best "
      << global.best_cost << " (" << global.termination << ")";
  if (local.termination != "not run") {
    out << "; local: " << local.evaluations << " evaluations, best " << local.best_cost << " ("
        << local.termination << ")";
  }
  out << "; result " << best.cost << (best.feasible() ? "" : " (infeasible)");
  return out.str();
}

}  // namespace tstune
