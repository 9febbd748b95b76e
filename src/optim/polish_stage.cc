// Polish stage: a derivative-free trust-region search (NLopt BOBYQA, in AUGLAG for the
// constraints) from the global best. The global stage's population searches locate a
// basin; BOBYQA's quadratic models descend it at a rate CMA-ES's sampling does not
// (docs/tuner.md, "the polish stage").
#include "optim/island.h"
#include "optim/stages.h"

namespace tstune {

void RunPolishStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best) {
  evaluator->BeginStage("polish", budget);
  Island s;
  s.stage = "polish";
  s.threads = std::max(1, options.threads);
  s.budget = budget;
  s.seed = options.seed;
  s.evaluator = evaluator;
  s.summary = &summary->polish;
  s.interrupt = options.interrupt;
  s.start = best->z();
  s.initial_step = options.polish_step;
  RunNloptIsland(*FindGlobalAlgorithm("LN_BOBYQA"), problem, &s);
  if (s.error) std::rethrow_exception(s.error);
  if (s.Interrupted()) s.termination = "interrupted";
  summary->polish.termination = s.termination;
  if (!s.best.empty()) summary->polish.best_cost = s.best.evaluation().cost;
  summary->polish.wall_time = evaluator->StageElapsed();
  best->Offer(s.best);
}

}  // namespace tstune
