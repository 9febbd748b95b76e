#include "tstune/optim/history.h"

#include "tstune/errors.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>


namespace tstune {

nlohmann::json EvaluationRecordToJson(const EvaluationRecord& r) {
  nlohmann::json line = r.fields;
  line["stage"] = r.key.stage;
  line["island"] = r.key.island;
  line["index"] = r.key.index;
  line["z"] = std::vector<double>(r.z.data(), r.z.data() + r.z.size());
  line["elapsed"] = std::isfinite(r.elapsed) ? nlohmann::json(r.elapsed) : nlohmann::json();
  return line;
}

EvaluationRecord EvaluationRecordFromJson(const nlohmann::json& j) {
  EvaluationRecord r;
  r.key.stage = j.at("stage").get<std::string>();
  r.key.island = j.at("island").get<int>();
  r.key.index = j.at("index").get<long>();
  const std::vector<double> z = j.at("z").get<std::vector<double>>();
  r.z = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  if (const auto it = j.find("elapsed"); it != j.end() && it->is_number()) r.elapsed = it->get<double>();
  r.fields = j;
  for (const char* own : {"stage", "island", "index", "z", "elapsed"}) r.fields.erase(own);
  return r;
}

EvaluationLog::EvaluationLog(const std::string& path, bool resume) : path_(path) {
  long valid_bytes = 0;
  if (resume) {
    std::ifstream in(path);
    if (!in) throw IoError(path + ": cannot read the history to resume from (" + std::strerror(errno) + ")");
    std::string line;
    long offset = 0;
    while (std::getline(in, line)) {
      const bool complete = !in.eof();  // the last line of a killed run may lack its newline
      offset += static_cast<long>(line.size()) + 1;
      if (!complete) break;
      try {
        EvaluationRecord r = EvaluationRecordFromJson(nlohmann::json::parse(line));
        records_[r.key] = std::move(r);
        valid_bytes = offset;
      } catch (const std::exception&) {
        break;  // a torn line: everything after it is evaluated again
      }
    }
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | (resume ? 0 : O_TRUNC), 0644);
  if (fd_ < 0) throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  // Cut a torn tail so that appended lines start on a line of their own.
  if (resume && ::ftruncate(fd_, valid_bytes) != 0) throw IoError(path + ": cannot truncate (" + std::strerror(errno) + ")");
  ::lseek(fd_, 0, SEEK_END);
}

EvaluationLog::~EvaluationLog() {
  if (fd_ >= 0) ::close(fd_);
}

const EvaluationRecord* EvaluationLog::Find(const EvaluationKey& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = records_.find(key);
  return it == records_.end() ? nullptr : &it->second;
}

double EvaluationLog::LargestElapsed(const std::string& stage) const {
  std::lock_guard<std::mutex> lock(mutex_);
  double largest = 0.0;
  for (const auto& [key, record] : records_) {
    if (key.stage == stage && record.elapsed > largest) largest = record.elapsed;
  }
  return largest;
}

void EvaluationLog::Append(const EvaluationRecord& record) {
  const std::string line = EvaluationRecordToJson(record).dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n <= 0) throw IoError(path_ + ": cannot append (" + std::strerror(errno) + ")");
    done += static_cast<size_t>(n);
  }
}

}  // namespace tstune
