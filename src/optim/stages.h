// The tuner's two stages (global_stage.cc, local_stage.cc); Tune (tuner.cc) runs them.
#pragma once

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {

// The NLopt islands in parallel from the problem's start point (island 0) and seeded
// random points (the others); offers each island's best to *best, in island order.
// Fills summary->global but for best_cost and wall_time.
void RunGlobalStage(const TunerOptions& options, const Problem& problem, Evaluator* evaluator,
                    TunerSummary* summary, Incumbent* best);

// Ceres from best->z(); offers the stage's best to *best and fills summary->local.
void RunLocalStage(const TunerOptions& options, const Problem& problem, Evaluator* evaluator,
                   TunerSummary* summary, Incumbent* best);

}  // namespace tstune
