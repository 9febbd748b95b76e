// history.jsonl: one line per cost evaluation, appended as it happens. It is also the
// checkpoint: NLopt and Ceres keep no state we can save, but both are deterministic for a
// seed, so a resumed run replays the same searches and answers every evaluation already on
// record from the file (no simulation), then carries on live. A line torn by a kill is
// ignored and evaluated again. A corrupt line in the middle is reported (warnings()), and
// it and everything after it are evaluated again.
//
// The first line may be a header, {"header": {"identity": ...}}: what every cost on record
// depends on (the tuning CLI writes the resolved config). A resumed log refuses a history
// whose identity differs, naming the first difference, so that a history copied from
// another run is never replayed as this one's. The history writes a record's key, z and elapsed time; the
// problem describes the rest (Problem::Describe) and reads it back (Problem::Restore).
#pragma once

#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>


namespace tstune {

struct EvaluationKey {
  std::string stage;  // "initial", "global", "local"
  int island = 0;     // global stage: which island; else 0
  long index = 0;     // 0, 1, 2, ... within (stage, island)
  bool operator<(const EvaluationKey& o) const {
    return std::tie(stage, island, index) < std::tie(o.stage, o.island, o.index);
  }
};

struct EvaluationRecord {
  EvaluationKey key;
  Eigen::VectorXd z;        // the optimizer's coordinates
  // The problem's fields of the record (Problem::Describe): a JSON object whose keys are
  // none of stage, island, index, z, elapsed.
  nlohmann::json fields = nlohmann::json::object();
  // Wall time [s] from the start of the stage to this record, summed over the sessions of
  // a resumed run; NaN in histories written before it was recorded. A replay reports the
  // stage's wall time from it, not the milliseconds the replay itself takes.
  double elapsed = std::numeric_limits<double>::quiet_NaN();
};

// One line of history.jsonl: the fields with the key, z and elapsed added.
nlohmann::json EvaluationRecordToJson(const EvaluationRecord& record);
// The inverse; throws nlohmann::json::exception when the key or z is missing.
EvaluationRecord EvaluationRecordFromJson(const nlohmann::json& line);

class EvaluationLog {
 public:
  // Opens (creating) path for appending. With resume, loads the records already there
  // (IoError when the file cannot be read). identity (null: none) is written as the header
  // of a new history; on resume the history's header must hold the same, else
  // HistoryMismatch names where they differ (a history without a header, too).
  EvaluationLog(const std::string& path, bool resume, const nlohmann::json& identity = nullptr);
  ~EvaluationLog();
  EvaluationLog(const EvaluationLog&) = delete;
  EvaluationLog& operator=(const EvaluationLog&) = delete;

  // The recorded evaluation for key, or nullptr.
  const EvaluationRecord* Find(const EvaluationKey& key) const;
  // Appends one line (thread-safe; a single write, flushed to the OS).
  void Append(const EvaluationRecord& record);
  size_t recorded() const { return records_.size(); }
  // The largest elapsed time [s] on record for a stage (0 without one): where a resumed
  // stage's clock goes on from.
  double LargestElapsed(const std::string& stage) const;
  // What loading found that the user should hear of: corrupt lines, with their numbers.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  long Load(const std::string& path, const nlohmann::json& identity);  // bytes of sound lines

  std::map<EvaluationKey, EvaluationRecord> records_;
  std::vector<std::string> warnings_;
  mutable std::mutex mutex_;
  int fd_ = -1;
  std::string path_;
};

}  // namespace tstune
