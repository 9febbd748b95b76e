// The tuner's two stages (global_stage.cc, local_stage.cc); Tune (tuner.cc) runs them.
#pragma once

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {

// The islands of PlanIslands(options.algorithm, options.islands) in parallel, together
// making at most `budget` evaluations; offers each island's best to *best, in island
// order. Fills summary->global but for best_cost and wall_time.
void RunGlobalStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best);

// BOBYQA (AUGLAG around it) from best->z(), restarted from its best while a search ends
// early and gains, making at most `budget` evaluations; offers the stage's best to *best
// and fills summary->polish.
void RunPolishStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best);

// Ceres from best->z(), making at most `budget` evaluations; offers the stage's best to
// *best and fills summary->local.
void RunLocalStage(const TunerOptions& options, const Problem& problem, long budget, Evaluator* evaluator,
                   TunerSummary* summary, Incumbent* best);

// How the total budget (TunerOptions::evaluations) splits: 1 for the start point, the
// local stage's share, the polish stage's (what lies beyond the global stage's minimum,
// up to its share), and the rest for the global stage.
struct BudgetSplit {
  long global = 0;
  long polish = 0;
  long local = 0;
};
BudgetSplit SplitBudget(const TunerOptions& options, int dimension);

}  // namespace tstune
