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

namespace {

// "tuning.weights.iae: 1 here, 2 in the history" for the first difference of two values.
std::string FirstDifference(const nlohmann::json& here, const nlohmann::json& there) {
  const nlohmann::json patch = nlohmann::json::diff(there, here);
  if (patch.empty()) return "";
  const std::string pointer = patch[0].value("path", "");
  std::string dotted = pointer.empty() ? "(the whole value)" : pointer.substr(1);
  for (char& c : dotted) c = c == '/' ? '.' : c;
  auto brief = [](const nlohmann::json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  };
  const nlohmann::json::json_pointer at(pointer);
  const std::string mine = here.contains(at) ? brief(here.at(at)) : "absent";
  const std::string theirs = there.contains(at) ? brief(there.at(at)) : "absent";
  return dotted + ": " + mine + " here, " + theirs + " in the history";
}

}  // namespace

long EvaluationLog::Load(const std::string& path, const nlohmann::json& identity) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot read the history to resume from (" + std::strerror(errno) + ")");
  std::string line;
  long offset = 0, valid_bytes = 0, number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    const bool complete = !in.eof();  // the last line of a killed run may lack its newline
    offset += static_cast<long>(line.size()) + 1;
    if (!complete) break;
    nlohmann::json parsed;
    try {
      parsed = nlohmann::json::parse(line);
      if (number == 1 && parsed.is_object() && parsed.contains("header")) {
        header_seen = true;
        const std::string difference = FirstDifference(identity, parsed["header"].value("identity", nlohmann::json()));
        if (!identity.is_null() && !difference.empty()) {
          throw HistoryMismatch(path + " was written for another config (" + difference +
                                "); resume it with its own config, or tune afresh into another directory");
        }
        valid_bytes = offset;
        continue;
      }
      EvaluationRecord r = EvaluationRecordFromJson(parsed);
      records_[r.key] = std::move(r);
      valid_bytes = offset;
    } catch (const HistoryMismatch&) {
      throw;
    } catch (const std::exception&) {
      // A torn or corrupt line: it and everything after it are evaluated again.
      long rest = 0;
      for (std::string ignored; std::getline(in, ignored);) ++rest;
      if (rest > 0) {
        warnings_.push_back(path + ": line " + std::to_string(number) + " is corrupt; it and the " +
                            std::to_string(rest) + " line(s) after it are evaluated again");
      }
      break;
    }
  }
  if (!identity.is_null() && !header_seen && !records_.empty()) {
    throw HistoryMismatch(path + ": has no header naming the config it was written for (a history of an older "
                          "tstune, or not a tstune history); tune afresh into another directory");
  }
  return valid_bytes;
}

EvaluationLog::EvaluationLog(const std::string& path, bool resume, const nlohmann::json& identity) : path_(path) {
  const long valid_bytes = resume ? Load(path, identity) : 0;
  // Append mode: every write lands at the end, whoever else has the file open.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | (resume ? 0 : O_TRUNC), 0644);
  if (fd_ < 0) throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  // Cut a torn tail so that appended lines start on a line of their own.
  if (resume && ::ftruncate(fd_, valid_bytes) != 0) throw IoError(path + ": cannot truncate (" + std::strerror(errno) + ")");
  if (!identity.is_null() && valid_bytes == 0) {
    const std::string header = nlohmann::json{{"header", {{"identity", identity}}}}.dump() + "\n";
    if (::write(fd_, header.data(), header.size()) != static_cast<ssize_t>(header.size())) {
      throw IoError(path + ": cannot write the header (" + std::strerror(errno) + ")");
    }
  }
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
