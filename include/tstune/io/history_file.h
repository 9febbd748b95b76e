// history.jsonl: the tuner's evaluation store as a file, one JSON line per evaluation,
// appended as it happens. It is also the checkpoint: a resumed run replays the same
// searches and answers every evaluation on record from the file (tstune/optim/
// evaluation_store.h). A line torn by a kill is ignored and evaluated again. A corrupt line
// in the middle is reported (warnings()), and it and everything after it are evaluated
// again.
//
// The first line may be a header, {"header": {"identity": ...}}: what every cost on record
// depends on (the tuning CLI writes the resolved config). A resumed history refuses one
// whose identity differs, naming the first difference, so that a history copied from
// another run is never replayed as this one's. The tuning CLI's identity also holds
// "arithmetic", the class of CPUs that compute its records' bits (ArithmeticClass,
// tstune/sim/simulation_engine.h); a difference there is named as such. Each record line holds the problem's fields
// (RecordFields) with "stage", "island", "index", "z" and "elapsed" added.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tstune/optim/evaluation_store.h"

namespace tstune {

// The stage's name in history.jsonl, summary.json and progress lines ("initial", "screen",
// "screen_full", "global", "polish", "local").
const char* StageName(Stage stage);

// A problem's fields as JSON and back: numbers, whole numbers, lists of numbers, tables
// (lists of lists) and groups (objects of numbers). FieldsFromJson throws RecordError for
// any other value, naming its key.
nlohmann::json FieldsToJson(const RecordFields& fields);
RecordFields FieldsFromJson(const nlohmann::json& object);

// One line of history.jsonl and back; RecordFromJson throws (RecordError or
// nlohmann::json::exception) when the key, z or a field cannot be read.
nlohmann::json RecordToJson(const EvaluationRecord& record);
EvaluationRecord RecordFromJson(const nlohmann::json& line);

class HistoryFile final : public EvaluationStore {
 public:
  // Opens (creating) path for appending. With resume, loads the records already there
  // (IoError when the file cannot be read). identity (null: none) is written as the header
  // of a new history; on resume the history's header must hold the same, else
  // HistoryMismatch names where they differ (a history without a header, too).
  HistoryFile(const std::string& path, bool resume, const nlohmann::json& identity = nullptr);
  ~HistoryFile() override;
  HistoryFile(const HistoryFile&) = delete;
  HistoryFile& operator=(const HistoryFile&) = delete;

  const EvaluationRecord* Find(const EvaluationKey& key) const override;
  // One line, a single write, flushed to the OS.
  void Append(const EvaluationRecord& record) override;
  double LargestElapsed(Stage stage) const override;
  std::size_t recorded() const override { return records_.size(); }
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
