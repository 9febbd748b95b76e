// Polish stage: a derivative-free trust-region search (NLopt BOBYQA, in AUGLAG for the
// constraints) from the global best. The global stage's population searches locate a
// basin; BOBYQA's quadratic models descend it at a rate CMA-ES's sampling does not
// (docs/history/tuner-log.md, "the polish stage"). A search that ends before the budget (converged,
// or NLopt's round-off limit) and improved on its start is started again from its best,
// with a fresh trust region and multipliers, until the budget is spent.
#include <algorithm>
#include <exception>
#include <string>

#include "optim/island.h"
#include "optim/stages.h"

namespace tstune {

void RunPolishStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best) {
  evaluator->BeginStage(Stage::kPolish, budget);
  Island s;
  s.stage = Stage::kPolish;
  s.threads = std::max(1, options.threads);
  s.budget = budget;
  s.seed = options.seed;
  s.evaluator = evaluator;
  s.summary = &summary->polish;
  s.interrupt = options.interrupt;
  s.initial_step = options.polish_step;
  s.own_count_only = true;
  s.best.Offer(*best);  // a restart must beat the global best, not only its own start
  const GlobalAlgorithm& bobyqa = *FindGlobalAlgorithm("LN_BOBYQA");
  int searches = 0;
  while (true) {
    const Evaluation before = s.best.evaluation();
    s.start = s.best.z();
    RunNloptIsland(bobyqa, problem, &s);
    ++searches;
    if (s.error) std::rethrow_exception(s.error);
    if (s.Interrupted()) {
      s.termination.reason = Termination::Reason::kInterrupted;
      break;
    }
    if (s.count >= s.budget || !IsBetter(s.best.evaluation(), before)) break;
  }
  s.termination.searches = searches;
  summary->polish.terminations = {s.termination};
  if (!s.best.empty()) summary->polish.best_cost = s.best.evaluation().cost;
  summary->polish.wall_time = evaluator->StageElapsed();
  best->Offer(s.best);
}

}  // namespace tstune
