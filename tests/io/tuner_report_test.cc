// The tuner's terminations in words: the texts summary.json has always held (the committed
// runs' summaries among them), made from the numbers the optimizer reports.
#include "tstune/io/tuner_report.h"

#include <gtest/gtest.h>

namespace tstune {
namespace {

using Reason = Termination::Reason;

Termination Of(Reason reason) {
  Termination t;
  t.reason = reason;
  return t;
}

TEST(TerminationText, WordsEachReasonAsSummaryJsonHasIt) {
  EXPECT_EQ(TerminationText(Of(Reason::kBudgetReached)), "evaluation budget reached");
  Termination surrogate = Of(Reason::kBudgetReached);
  surrogate.runs = 23;
  surrogate.continued_from = 4620;
  EXPECT_EQ(TerminationText(surrogate),
            "evaluation budget reached (23 runs; the best one continued from evaluation 4620)");
  surrogate.continued_from = -1;
  EXPECT_EQ(TerminationText(surrogate), "evaluation budget reached (23 runs)");
  Termination local = Of(Reason::kBudgetReached);
  local.rounds = 3;
  EXPECT_EQ(TerminationText(local), "evaluation budget reached after 3 round(s)");
  Termination solver = Of(Reason::kSolver);
  solver.detail = "CONVERGENCE: Function tolerance reached.";
  EXPECT_EQ(TerminationText(solver), "CONVERGENCE: Function tolerance reached.");
  solver.rounds = 2;
  EXPECT_EQ(TerminationText(solver),
            "augmented Lagrangian, 2 round(s); last: CONVERGENCE: Function tolerance reached.");
  Termination polish = Of(Reason::kConvergedParameters);
  polish.searches = 2;
  EXPECT_EQ(TerminationText(polish), "converged (parameter tolerance) (2 searches)");
  EXPECT_EQ(TerminationText(Of(Reason::kTimeLimit)), "time limit reached");
  EXPECT_EQ(TerminationText(Of(Reason::kInterrupted)), "interrupted");
  EXPECT_EQ(TerminationText(Of(Reason::kConvergedCost)), "converged (cost tolerance)");
  EXPECT_EQ(TerminationText(Of(Reason::kConverged)), "converged");
}

TEST(StageTerminationText, JoinsTheIslandsOrSaysNotRun) {
  StageSummary stage;
  EXPECT_EQ(StageTerminationText(stage), "not run");
  EXPECT_EQ(StageSummaryToJson(stage).at("termination"), "not run");
  EXPECT_TRUE(StageSummaryToJson(stage).at("best_cost").is_null());
  Termination surrogate = Of(Reason::kBudgetReached);
  surrogate.runs = 4;
  surrogate.continued_from = 1078;
  stage.terminations = {surrogate, Of(Reason::kBudgetReached)};
  EXPECT_EQ(
      StageTerminationText(stage),
      "evaluation budget reached (4 runs; the best one continued from evaluation 1078); evaluation budget reached");
}

}  // namespace
}  // namespace tstune
