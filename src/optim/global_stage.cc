// Global stage: the islands of the plan (PlanIslands), in parallel, each on its share of
// the stage's budget.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "optim/island.h"
#include "optim/stages.h"
#include "tstune/optim/algorithms.h"

namespace tstune {
namespace {

// Budgets from the shares, rounded down, the remainder one each to the first islands:
// they sum to `total` exactly.
std::vector<long> IslandBudgets(const std::vector<IslandPlan>& plan, long total) {
  std::vector<long> budgets;
  long given = 0;
  for (const IslandPlan& p : plan) {
    budgets.push_back(static_cast<long>(std::floor(p.share * static_cast<double>(total) + 1e-9)));
    given += budgets.back();
  }
  for (size_t i = 0; given < total; i = (i + 1) % budgets.size(), ++given) ++budgets[i];
  return budgets;
}

// The islands' terminations, each distinct one once, in island order.
std::vector<Termination> Terminations(const std::vector<Island>& islands) {
  std::vector<Termination> distinct;
  for (const Island& s : islands) {
    if (std::find(distinct.begin(), distinct.end(), s.termination) == distinct.end()) distinct.push_back(s.termination);
  }
  return distinct;
}

}  // namespace

void RunGlobalStage(const TunerOptions& options, const Problem& problem, long budget, double time_limit,
                    const ScreeningLeads& leads, Evaluator* evaluator, TunerSummary* summary, Incumbent* best) {
  const int threads = std::max(1, options.threads);
  const std::vector<IslandPlan> plan = PlanIslands(options.algorithm, options.islands);  // throws on a bad name
  const std::vector<long> budgets = IslandBudgets(plan, budget);
  std::vector<Island> islands(plan.size());
  const int count = static_cast<int>(plan.size());
  const int concurrent = std::min(count, threads);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < count; i = next++) {
      Island& s = islands[i];
      s.index = i;
      s.threads = std::max(1, threads / concurrent);
      s.batch = options.surrogate_batch;
      s.budget = budgets[i];
      s.seed = options.seed;
      s.time_limit = time_limit;
      s.evaluator = evaluator;
      s.summary = &summary->global;
      s.interrupt = options.interrupt;
      if (i == 0) s.leads = leads.points, s.lead_evaluations = leads.evaluations;
      if (s.budget == 0) continue;  // its termination says: budget reached
      try {
        if (plan[i].algorithm->library == AlgorithmLibrary::kNlopt) {
          RunNloptIsland(*plan[i].algorithm, problem, &s);
        } else if (plan[i].algorithm->library == AlgorithmLibrary::kPagmo) {
          RunPagmoIsland(*plan[i].algorithm, problem, &s);
        } else {
          RunSurrogateIsland(problem, &s);
        }
      } catch (...) {
        if (!s.error) s.error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> workers;
  for (int w = 0; w < concurrent; ++w) workers.emplace_back(worker);
  for (std::thread& w : workers) w.join();
  // Ties go to the lower island, so that the result does not depend on timing.
  for (const Island& s : islands) {
    if (s.error) std::rethrow_exception(s.error);
    best->Offer(s.best);
  }
  summary->global.terminations = Terminations(islands);
}

}  // namespace tstune
