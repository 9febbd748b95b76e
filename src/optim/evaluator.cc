#include "optim/evaluator.h"

#include <string>

#include "tstune/errors.h"

namespace tstune {

namespace {

std::string Name(const EvaluationKey& key) {
  return key.stage + "/" + std::to_string(key.island) + "/" + std::to_string(key.index);
}

}  // namespace

bool Evaluator::Replay(const EvaluationKey& key, const Eigen::VectorXd& z, Evaluation* out) const {
  const EvaluationRecord* record = options_.log ? options_.log->Find(key) : nullptr;
  if (!record) return false;
  if (record->z.size() != z.size() ||
      (record->z - z).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + z.cwiseAbs().maxCoeff())) {
    throw HistoryMismatch("--resume: the history does not match this config (evaluation " + Name(key) +
                          " was at another point); resume with the run's own config.json, and a build whose search "
                          "is the same (summary.json names the build that wrote the run)");
  }
  try {
    *out = problem_.Restore(record->fields);
  } catch (const nlohmann::json::exception& e) {
    throw HistoryMismatch("--resume: evaluation " + Name(key) + " of the history cannot be read: " + e.what());
  } catch (const HistoryMismatch& e) {
    throw HistoryMismatch("--resume: evaluation " + Name(key) + " of the history does not match: " + e.what());
  }
  if (static_cast<int>(out->constraints.size()) != problem_.num_constraints()) {
    throw HistoryMismatch("--resume: evaluation " + Name(key) + " of the history has " +
                          std::to_string(out->constraints.size()) + " constraint values; this config has " +
                          std::to_string(problem_.num_constraints()));
  }
  if (static_cast<int>(out->residuals.size()) != problem_.num_residuals()) {
    throw HistoryMismatch("--resume: evaluation " + Name(key) + " of the history has " +
                          std::to_string(out->residuals.size()) + " residuals; this config has " +
                          std::to_string(problem_.num_residuals()));
  }
  return true;
}

void Evaluator::Record(const EvaluationKey& key, const Eigen::VectorXd& z, const Evaluation& e) {
  if (!options_.log) return;
  options_.log->Append({key, z, problem_.Describe(z, e), StageElapsed()});
}

std::vector<Evaluation> Evaluator::Run(const std::string& stage, int island, long first_index,
                                       const std::vector<Eigen::VectorXd>& points, int threads,
                                       StageSummary* summary) {
  std::vector<Evaluation> out(points.size());
  std::vector<Eigen::VectorXd> missing;
  std::vector<size_t> missing_at;
  long replayed = 0;
  for (size_t p = 0; p < points.size(); ++p) {
    if (Replay({stage, island, first_index + static_cast<long>(p)}, points[p], &out[p])) {
      ++replayed;
    } else {
      missing.push_back(points[p]);
      missing_at.push_back(p);
    }
  }
  if (!missing.empty()) {
    std::vector<Evaluation> fresh = problem_.EvaluateBatch(missing, threads);
    for (size_t m = 0; m < missing.size(); ++m) {
      const size_t p = missing_at[m];
      out[p] = std::move(fresh[m]);
      Record({stage, island, first_index + static_cast<long>(p)}, points[p], out[p]);
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  summary->replayed += replayed;
  summary->evaluations += static_cast<long>(points.size());
  for (size_t p = 0; p < points.size(); ++p) best_.Offer(points[p], out[p]);
  summary->best_cost = best_.evaluation().cost;
  if (options_.progress) {
    options_.progress({stage, summary->evaluations, budget_, best_.evaluation().cost, StageElapsedLocked()});
  }
  return out;
}

void Evaluator::BeginStage(const std::string& stage, long budget) {
  const double on_record = options_.log ? options_.log->LargestElapsed(stage) : 0.0;
  std::lock_guard<std::mutex> lock(mutex_);
  budget_ = budget;
  best_ = Incumbent();
  stage_start_ = Clock::now();
  replayed_elapsed_ = on_record;
}

double Evaluator::StageElapsed() {
  std::lock_guard<std::mutex> lock(mutex_);
  return StageElapsedLocked();
}

double Evaluator::StageElapsedLocked() const {
  return replayed_elapsed_ + std::chrono::duration<double>(Clock::now() - stage_start_).count();
}

}  // namespace tstune
