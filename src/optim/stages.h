// The tuner's stages (screening_stage.cc, global_stage.cc, polish_stage.cc,
// local_stage.cc); Tune (tuner.cc) runs them in that order.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {

// The screening stage (screening_stage.cc), when it runs: the problem's stand-in, `budget`
// of the global stage's evaluations, and as many evaluations of the stand-in they buy.
struct ScreeningPlan {
  std::unique_ptr<Problem> problem;  // nullptr: no screening stage
  double cost_ratio = 1.0;           // one evaluation of it, in evaluations of the problem
  long budget = 0;                   // in evaluations of the problem, taken from the global stage
  long evaluations = 0;              // of the stand-in: floor(budget / cost_ratio)
};
// The plan for options.screening_share of the global stage's `global_budget`: none when
// the share is 0, island 0 of the global plan is not a surrogate island or the problem has
// no stand-in.
ScreeningPlan PlanScreening(const TunerOptions& options, const Problem& problem, long global_budget);
// Where the screening stage leaves the global stage's island 0: points, best first, the
// first evaluations.size() of them evaluated on the problem itself.
struct ScreeningLeads {
  std::vector<Eigen::VectorXd> points;
  std::vector<Evaluation> evaluations;
};
// A surrogate search of the stand-in on an evaluator of its own (history stage
// "screen"); the best point of each of its runs is evaluated on the problem itself through
// `evaluator` (the global stage's) as the run ends (stage "screen_full", paid for out of the plan's budget) and
// offered to *best. Fills summary->screen, screen_full and screen_cost_ratio; returns
// those points by their evaluations, then the stand-in's other leads (Island::found_leads).
ScreeningLeads RunScreeningStage(const TunerOptions& options, const ScreeningPlan& plan, Evaluator* evaluator,
                                 TunerSummary* summary, Incumbent* best);

// The islands of PlanIslands(options.algorithm, options.islands) in parallel, together
// making at most `budget` evaluations; offers each island's best to *best, in island
// order; island 0, a surrogate island then, starts from `leads` when there are any; each
// island stops at `time_limit` [s] of the stage (0: none; options.time_limit less what the
// screening stage took). Fills summary->global but for best_cost and wall_time.
void RunGlobalStage(const TunerOptions& options, const Problem& problem, long budget, double time_limit,
                    const ScreeningLeads& leads, Evaluator* evaluator, TunerSummary* summary, Incumbent* best);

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
