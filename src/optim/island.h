// One island of the global stage: an independent seeded search with its own budget and
// history keys (global/<index>/0, 1, 2, ...). The NLopt islands (nlopt_island.cc) and
// the pagmo2 population islands (pagmo_island.cc) and the surrogate island
// (surrogate_island.cc) fill the same record.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/evaluator.h"
#include "optim/incumbent.h"
#include "tstune/optim/algorithms.h"
#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {

struct Island {
  Stage stage = Stage::kGlobal;  // the history key's stage
  int index = 0;
  int threads = 1;                             // evaluations at once within this island
  int batch = TunerOptions().surrogate_batch;  // points a surrogate island asks for at a time
  long budget = 0;                             // evaluations this island may make; never exceeded
  std::uint64_t seed = 1;
  double time_limit = 0.0;  // [s] of the stage; 0: none
  Evaluator* evaluator = nullptr;
  StageSummary* summary = nullptr;
  const std::atomic<bool>* interrupt = nullptr;
  // NLopt: where the search starts (empty: IslandStart) and its initial step, as a
  // fraction of each box width (0: NLopt's default).
  Eigen::VectorXd start;
  double initial_step = 0.0;
  // NLopt: stop only on this island's own count. NLopt's maxeval also counts the repeated
  // points the cache answers (AUGLAG starts each inner search at its last point), so it
  // ends a search short of the budget; the global islands keep it, as measured.
  bool own_count_only = false;
  // Surrogate: points (box coordinates, best first) its search starts from instead of a
  // design of its own, refining the best of them to the end of its budget without
  // restarts (the screening stage's leads); the first lead_evaluations.size() of them
  // come evaluated (not counted in this island's budget), the others (at most 2 (d + 1))
  // are its first evaluations.
  std::vector<Eigen::VectorXd> leads;
  std::vector<Evaluation> lead_evaluations;
  // Surrogate: told of the best point (box coordinates) of each run as the run ends
  // (converged, or `last`, at the end of the budget); it may lower `budget`.
  std::function<void(const Eigen::VectorXd& z, bool last)> run_ended;
  // Surrogate: a run has converged, and a fresh one starts, once its step (first 0.2 of
  // the unit box) has halved this many times; the best run, continued to the end of the
  // budget, refines to 6 halvings (0.2/64) whatever this is.
  int halvings_to_converge = 6;
  // Filled by the run:
  long count = 0;  // evaluations so far: the next history index
  Incumbent best;
  Termination termination;
  std::exception_ptr error;
  // Surrogate: where a search of the problem itself should start (at most 2 (d + 1)
  // points, best first): the best point of each run, then the best run's other points by
  // rank.
  std::vector<Eigen::VectorXd> found_leads;

  bool Interrupted() const { return interrupt && interrupt->load(); }
  bool OutOfTime() const { return time_limit > 0.0 && evaluator->StageElapsed() >= time_limit; }
  // True, with the termination set, when the search must stop now: interrupted, or past
  // the time limit.
  bool StopRequested() {
    if (Interrupted()) {
      termination.reason = Termination::Reason::kInterrupted;
      return true;
    }
    if (OutOfTime()) {
      termination.reason = Termination::Reason::kTimeLimit;
      return true;
    }
    return false;
  }
};

// Island 0 starts from the problem's start point, the others from seeded random points.
Eigen::VectorXd IslandStart(std::uint64_t seed, const Problem& problem, int island);

void RunNloptIsland(const GlobalAlgorithm& algorithm, const Problem& problem, Island* island);
void RunPagmoIsland(const GlobalAlgorithm& algorithm, const Problem& problem, Island* island);
// The surrogate island (surrogate_island.cc): DYCORS with constraint surrogates.
void RunSurrogateIsland(const Problem& problem, Island* island);

}  // namespace tstune
