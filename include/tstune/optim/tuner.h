// The tuner: a global stage (independent seeded islands in parallel: the surrogate search,
// NLopt searches and pagmo2 population searches, see algorithms.h), then, when asked for
// (both off by default), a polish stage (BOBYQA from the global best) and a Ceres
// trust-region refinement with a parallel central-difference Jacobian. Options, then Tune,
// then a Summary (Ceres's shape). It minimises any Problem.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tstune/optim/evaluation_store.h"
#include "tstune/optim/problem.h"

namespace tstune {

struct TunerProgress {
  Stage stage = Stage::kInitial;
  long evaluations = 0;  // so far in this stage (replayed ones included)
  long budget = 0;       // of this stage (the most it may make)
  double best_cost = 0.0;
  double elapsed = 0.0;          // [s] in this stage, the replayed records' time included
  long replayed = 0;             // of the evaluations, answered from the history
  double session_elapsed = 0.0;  // [s] in this stage in this process: what a rate is of
};

struct TunerOptions {
  // Global stage.
  std::string algorithm = "auto";  // a GlobalAlgorithms() name or "auto" (PlanIslands)
  // The TOTAL budget: the start point, every island, the polish and the local stage
  // together never make more evaluations. The local stage takes at most a tenth of it
  // (SplitBudget).
  long evaluations = 1200;
  double time_limit = 0.0;  // [s] of the screening and global stages together; 0: none (a limit breaks reproducibility)
  int islands = 2;          // independent seeded searches, run in parallel
  // Points a surrogate island (RBF_DYCORS, auto's island 0) asks for at a time, evaluated
  // as one batch: more keep more cores or MPI ranks busy, and fill the batched engine's
  // lanes. The result depends on it (it is part of the search), never on the threads.
  // 8 since 2026-12-25: at 2 the medians over seeds were the same (docs/tuner.md), and a
  // tuning took twice as long.
  int surrogate_batch = 8;
  // Screening stage: when the problem has a cheaper stand-in (Problem::Screening: the
  // tuning cost at one integration step per sample) and island 0 is a surrogate island, this
  // share of the global stage's budget goes first to a surrogate search of the stand-in
  // (each of its evaluations counted at its cost ratio); island 0 then starts from its
  // leads and refines them on the problem itself. 0: none.
  double screening_share = 0.8;
  std::uint64_t seed = 1;
  // Polish stage: NLopt BOBYQA (in AUGLAG for the constraints) from the global best. It
  // gets what the budget holds beyond polish_after_per_gain evaluations per tuned gain for
  // the global stage, at most polish_share of it (SplitBudget); polish_share 0 (the
  // default: after the surrogate search of auto it found nothing, docs/tuner.md): none.
  double polish_share = 0.0;
  int polish_after_per_gain = 40;
  double polish_step = 0.1;  // BOBYQA's first radius, a fraction of each box width; 0: NLopt's (a quarter)
  // Local stage: Ceres from the best point. Off by default: after the surrogate search
  // of auto the same evaluations bought more in the global stage (docs/tuner.md).
  bool local = false;
  int local_iterations = 15;  // Ceres trust-region iterations
  double fd_step = 0.005;     // central-difference step, as a fraction of each box width
  // Ceres fits the problem's smooth stand-ins (Evaluation::smooth_residuals and
  // smooth_constraints) where it has them; false (the default, measured better on the
  // tuning cost: docs/tuner.md): the exact residuals and constraints. Points are ranked
  // by the exact cost either way.
  bool local_smooth = false;
  // Running.
  int threads = 2;                                     // evaluations at once
  EvaluationStore* history = nullptr;                  // records, and replays on resume
  std::function<void(const TunerProgress&)> progress;  // called after each evaluation (serialised)
  const std::atomic<bool>* interrupt = nullptr;        // set to stop early (Ctrl-C)
};

// Why a stage or one of its islands stopped, in numbers: tstune/io/tuner_report.h words it.
struct Termination {
  enum class Reason {
    kBudgetReached,        // its evaluations are spent
    kTimeLimit,            // TunerOptions::time_limit
    kInterrupted,          // TunerOptions::interrupt
    kStopped,              // the library stopped without saying why
    kTargetReached,        // a target cost
    kConverged,            // the search's own convergence test
    kConvergedCost,        // NLopt: the cost tolerance
    kConvergedParameters,  // NLopt: the parameter tolerance
    kSolver,               // the local solver's own report, in detail
    kFailure,              // the library failed, in detail
  };
  Termination() = default;
  Termination(Reason why) : reason(why) {}  // NOLINT: a reason alone is a termination

  Reason reason = Reason::kBudgetReached;
  int runs = 1;              // surrogate island: the runs it made
  long continued_from = -1;  // surrogate island: the evaluation its best run continued from (-1: none)
  int searches = 1;          // polish stage: the BOBYQA searches it made
  int rounds = -1;           // local stage: augmented-Lagrangian rounds (-1: none)
  std::string detail;        // kSolver, kFailure: the library's own words
  bool operator==(const Termination& o) const {
    return reason == o.reason && runs == o.runs && continued_from == o.continued_from && searches == o.searches &&
           rounds == o.rounds && detail == o.detail;
  }
};

struct StageSummary {
  // Each distinct way the stage (or its islands, in island order) stopped; empty: the
  // stage did not run.
  std::vector<Termination> terminations;
  long evaluations = 0;  // including replayed
  long replayed = 0;     // answered from the history
  double best_cost = std::numeric_limits<double>::infinity();
  double wall_time = 0.0;  // [s]
  bool ran() const { return !terminations.empty(); }
};

struct TunerSummary {
  // screen: the stand-in's evaluations; screen_full: its runs' best points evaluated on
  // the problem itself (both only with a screening stage).
  StageSummary screen, screen_full, global, polish, local;
  // What one screening evaluation costs in evaluations of the problem (screen.evaluations
  // of them count as screen.evaluations * screen_cost_ratio towards the budget).
  double screen_cost_ratio = 0.0;
  Eigen::VectorXd initial_z, best_z;
  Evaluation initial, best;  // at the problem's start point and at the result
  bool interrupted = false;
};

// Minimises the problem's cost (feasible points first) over its box, starting from its
// start point; every evaluated point is inside the box. Throws what the problem throws,
// HistoryMismatch when options.history holds records of another search, and
// std::invalid_argument for an algorithm name GlobalAlgorithms() does not know.
void Tune(const TunerOptions& options, const Problem& problem, TunerSummary* summary);

}  // namespace tstune
