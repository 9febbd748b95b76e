// Screening stage: a surrogate search of the problem's cheaper stand-in
// (Problem::Screening; the tuning cost integrated at one RK4 step per controller sample).
// Most of a search's evaluations only tell basins apart, and the stand-in ranks points
// as the problem does (docs/tuner.md, "The screening stage") at a fraction of the cost
// (TuningCost::ScreeningCostRatio): several times the evaluations find more basins. The stand-in's costs are not the problem's, so the best
// point of each of its runs is evaluated on the problem itself as the run ends (history
// stage "screen_full"): those are results, and the global stage's surrogate island starts
// from them and the stand-in's other leads.
#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>

#include "optim/island.h"
#include "optim/stages.h"
#include "tstune/errors.h"

namespace tstune {

namespace {
// The screening search's seed differs from island 0's, so the two do not draw the same designs.
constexpr std::uint64_t kScreeningSeedOffset = 0x9e3779b97f4a7c15ULL;
// A stand-in run has converged at a step of 0.2/16 of the box, not the global stage's
// 0.2/64: more and shorter runs see more basins, and island 0 refines their bests on the
// config's cost (measured with the stand-in counted at 0.25: robust seeds 1-3 spread
// 1.19 % against 7.08 %, paper-sampled seeds 1-20 median 0.227219 against 0.227183;
// docs/history/tuner-log.md, "shorter stand-in runs").
constexpr int kStandInRunHalvings = 4;

// A full evaluation is paid for with the stand-in evaluations it costs.
long FullEvaluationCost(const ScreeningPlan& plan) {
  return static_cast<long>(std::ceil(1.0 / plan.cost_ratio - 1e-9));
}
}  // namespace

ScreeningPlan PlanScreening(const TunerOptions& options, const Problem& problem, long global_budget) {
  ScreeningPlan plan;
  if (!(options.screening_share > 0.0)) return plan;
  const std::vector<IslandPlan> islands = PlanIslands(options.algorithm, options.islands);
  if (islands.front().algorithm->library != AlgorithmLibrary::kSurrogate) return plan;
  double ratio = 1.0;
  plan.problem = problem.Screening(&ratio);
  if (!plan.problem) return plan;
  plan.cost_ratio = ratio;
  plan.budget = static_cast<long>(std::floor(options.screening_share * static_cast<double>(global_budget) + 1e-9));
  plan.evaluations = static_cast<long>(std::floor(static_cast<double>(plan.budget) / ratio + 1e-9));
  // Too small to pay for one full evaluation besides the reserved one: no screening stage
  // (its budget stays with the global stage).
  if (plan.evaluations <= 2 * FullEvaluationCost(plan)) return ScreeningPlan();
  // A history written without a screening stage (by a build before it: a run with the
  // share 0 resumes with its config's 0 and plans none) has global records and no
  // screening ones: replaying it would append a screening stage to it and then fail at
  // its first global record. Refused before anything is written.
  const EvaluationStore* history = options.history;
  if (history && history->Find({Stage::kGlobal, 0, 0}) && !history->Find({Stage::kScreen, 0, 0})) {
    throw HistoryMismatch("the history was written without a screening stage, by a build before it",
                          HistoryMismatch::Advice::kTheBuildThatWroteIt);
  }
  return plan;
}

ScreeningLeads RunScreeningStage(const TunerOptions& options, const ScreeningPlan& plan, Evaluator* evaluator,
                                 TunerSummary* summary, Incumbent* best) {
  const long full_cost = FullEvaluationCost(plan);
  Evaluator screening_evaluator(*plan.problem, options);  // its records are the stand-in's
  screening_evaluator.BeginStage(Stage::kScreen, plan.evaluations);
  evaluator->BeginStage(Stage::kScreenFull, plan.budget);
  Island s;
  s.stage = Stage::kScreen;
  s.threads = std::max(1, options.threads);
  s.batch = options.surrogate_batch;
  s.budget = plan.evaluations - full_cost;  // the last run's full evaluation is reserved
  s.seed = options.seed + kScreeningSeedOffset;
  s.time_limit = options.time_limit;
  s.evaluator = &screening_evaluator;
  s.summary = &summary->screen;
  s.interrupt = options.interrupt;
  s.halvings_to_converge = kStandInRunHalvings;
  ScreeningLeads leads;
  s.run_ended = [&](const Eigen::VectorXd& z, bool last) {
    // A run can end where an earlier one did (a crossed design point may be its parent;
    // the continued best run may gain nothing): that point is evaluated once.
    if (std::find(leads.points.begin(), leads.points.end(), z) != leads.points.end()) return;
    if (!last) {
      if (s.budget - s.count < 2 * full_cost) return;  // a run's best the budget cannot pay for
      s.budget -= full_cost;
    }
    const long index = static_cast<long>(leads.evaluations.size());
    leads.points.push_back(z);
    leads.evaluations.push_back(
        evaluator->Run(Stage::kScreenFull, 0, index, {z}, s.threads, &summary->screen_full).front());
    best->Offer(z, leads.evaluations.back());
  };
  if (s.budget > 0) RunSurrogateIsland(*plan.problem, &s);
  if (s.error) std::rethrow_exception(s.error);
  summary->screen.terminations = {s.termination};
  summary->screen.wall_time = screening_evaluator.StageElapsed();
  summary->screen_full.terminations = {s.termination};
  summary->screen_full.wall_time = evaluator->StageElapsed();
  summary->screen_cost_ratio = plan.cost_ratio;
  // The runs' bests by their full evaluations, then the stand-in's other leads.
  std::vector<size_t> order(leads.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return IsBetter(leads.evaluations[a], leads.evaluations[b]); });
  ScreeningLeads ranked;
  for (size_t k : order) ranked.points.push_back(leads.points[k]), ranked.evaluations.push_back(leads.evaluations[k]);
  for (const Eigen::VectorXd& z : s.found_leads) {
    if (std::find(ranked.points.begin(), ranked.points.end(), z) == ranked.points.end()) ranked.points.push_back(z);
  }
  return ranked;
}

}  // namespace tstune
