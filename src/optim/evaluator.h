// Evaluates points under history keys: answers recorded ones from the history (checking that
// the record is at the same point), evaluates the rest in one batch, records them, keeps
// the stage's best and reports progress. Thread-safe (the islands share one).
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/incumbent.h"
#include "tstune/optim/problem.h"
#include "tstune/optim/tuner.h"

namespace tstune {

class Evaluator {
 public:
  Evaluator(const Problem& problem, const TunerOptions& options) : problem_(problem), options_(options) {}

  // The evaluations of points, keyed (stage, island, first_index + p); counts them (and
  // the replayed ones) in *summary. Throws HistoryMismatch for a record at another point.
  std::vector<Evaluation> Run(Stage stage, int island, long first_index, const std::vector<Eigen::VectorXd>& points,
                              int threads, StageSummary* summary);

  // Starts counting a new stage for progress reports. A resumed stage's clock goes on
  // from the largest elapsed time on record for it (all islands' records, replayed or not
  // yet), so that fresh records never get a smaller one.
  void BeginStage(Stage stage, long budget);

  // The stage's wall time [s] so far: what the replayed records took when they were
  // evaluated, plus this session's time.
  double StageElapsed();

 private:
  using Clock = std::chrono::steady_clock;

  // The recorded evaluation of key at z, or false when there is none.
  bool Replay(const EvaluationKey& key, const Eigen::VectorXd& z, Evaluation* out) const;
  void Record(const EvaluationKey& key, const Eigen::VectorXd& z, const Evaluation& e);
  double StageElapsedLocked() const;

  const Problem& problem_;
  const TunerOptions& options_;
  std::mutex mutex_;
  Incumbent best_;  // of the stage
  long budget_ = 0;
  Clock::time_point stage_start_ = Clock::now();
  double replayed_elapsed_ = 0.0;  // the largest elapsed time on record for this stage
};

}  // namespace tstune
