#include "optim/evaluator.h"

#include <string>

#include "tstune/errors.h"

namespace tstune {

namespace {

// "evaluation 3 of island 0 of the global stage": the key in words, for a message.
std::string Name(const EvaluationKey& key) {
  static const char* const kStages[] = {"the start point",
                                        "the screening stage's stand-in",
                                        "the screening stage's full",
                                        "the global stage",
                                        "the polish stage",
                                        "the local stage"};
  return "evaluation " + std::to_string(key.index) + " of island " + std::to_string(key.island) + " of " +
         kStages[static_cast<int>(key.stage)];
}

}  // namespace

bool Evaluator::Replay(const EvaluationKey& key, const Eigen::VectorXd& z, Evaluation* out) const {
  const EvaluationRecord* record = options_.history ? options_.history->Find(key) : nullptr;
  if (!record) return false;
  if (record->z.size() != z.size() || (record->z - z).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + z.cwiseAbs().maxCoeff())) {
    throw HistoryMismatch("the history does not match this problem (" + Name(key) + " was at another point)",
                          HistoryMismatch::Advice::kSameProblemAndBuild);
  }
  const auto mismatch = [&](const std::string& what) {
    return HistoryMismatch("the history's " + Name(key) + " " + what, HistoryMismatch::Advice::kSameProblemAndBuild);
  };
  try {
    *out = problem_.Restore(record->fields);
  } catch (const RecordError& e) {
    throw mismatch(std::string("cannot be read: ") + e.what());
  } catch (const HistoryMismatch& e) {
    throw mismatch(std::string("does not match: ") + e.what());
  }
  if (static_cast<int>(out->constraints.size()) != problem_.num_constraints()) {
    throw mismatch("has " + std::to_string(out->constraints.size()) + " constraint values; this problem has " +
                   std::to_string(problem_.num_constraints()));
  }
  if (static_cast<int>(out->residuals.size()) != problem_.num_residuals()) {
    throw mismatch("has " + std::to_string(out->residuals.size()) + " residuals; this problem has " +
                   std::to_string(problem_.num_residuals()));
  }
  return true;
}

void Evaluator::Record(const EvaluationKey& key, const Eigen::VectorXd& z, const Evaluation& e) {
  if (!options_.history) return;
  options_.history->Append({key, z, problem_.Describe(z, e), StageElapsed()});
}

std::vector<Evaluation> Evaluator::Run(Stage stage, int island, long first_index,
                                       const std::vector<Eigen::VectorXd>& points, int threads, StageSummary* summary) {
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
    const double session = std::chrono::duration<double>(Clock::now() - stage_start_).count();
    options_.progress({stage, summary->evaluations, budget_, best_.evaluation().cost, StageElapsedLocked(),
                       summary->replayed, session});
  }
  return out;
}

void Evaluator::BeginStage(Stage stage, long budget) {
  const double on_record = options_.history ? options_.history->LargestElapsed(stage) : 0.0;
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
