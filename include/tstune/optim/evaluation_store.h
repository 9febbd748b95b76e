// Where the tuner records its evaluations and, on resume, finds them again. The tuner's
// searches are deterministic for a seed, so a resumed run replays them and answers every
// evaluation on record from the store (no simulation), then carries on live. The store is
// an interface: tstune/io/history_file.h keeps it in a history.jsonl file; a test may keep
// it in memory.
#pragma once

#include <cstddef>
#include <limits>
#include <tuple>

#include <Eigen/Core>

#include "tstune/optim/record.h"

namespace tstune {

// The tuner's stages, in the order they run.
enum class Stage {
  kInitial,     // the start point
  kScreen,      // the screening stage's stand-in evaluations
  kScreenFull,  // the screening runs' best points on the problem itself
  kGlobal,      // the islands
  kPolish,      // BOBYQA from the global best
  kLocal,       // Ceres from the best point
};

struct EvaluationKey {
  Stage stage = Stage::kInitial;
  int island = 0;  // global stage: which island; else 0
  long index = 0;  // 0, 1, 2, ... within (stage, island)
  bool operator<(const EvaluationKey& o) const {
    return std::tie(stage, island, index) < std::tie(o.stage, o.island, o.index);
  }
};

struct EvaluationRecord {
  EvaluationKey key;
  Eigen::VectorXd z;    // the optimizer's coordinates
  RecordFields fields;  // the problem's part (Problem::Describe)
  // Wall time [s] from the start of the stage to this record, summed over the sessions of
  // a resumed run; NaN when it was not recorded. A replay reports the stage's wall time
  // from it, not the milliseconds the replay itself takes.
  double elapsed = std::numeric_limits<double>::quiet_NaN();
};

class EvaluationStore {
 public:
  virtual ~EvaluationStore() = default;
  // The recorded evaluation for key, or nullptr. Thread-safe.
  virtual const EvaluationRecord* Find(const EvaluationKey& key) const = 0;
  // Records one evaluation. Thread-safe; throws IoError when it cannot be kept.
  virtual void Append(const EvaluationRecord& record) = 0;
  // The largest elapsed time [s] on record for a stage (0 without one): where a resumed
  // stage's clock goes on from.
  virtual double LargestElapsed(Stage stage) const = 0;
  // How many records were on record when the store was opened.
  virtual std::size_t recorded() const = 0;
};

}  // namespace tstune
