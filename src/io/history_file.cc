#include "tstune/io/history_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>

#include "tstune/enum_names.h"
#include "tstune/errors.h"
#include "tstune/io/serialization.h"

namespace tstune {
namespace {

constexpr EnumName<Stage> kStageNames[] = {
    {Stage::kInitial, "initial"}, {Stage::kScreen, "screen"}, {Stage::kScreenFull, "screen_full"},
    {Stage::kGlobal, "global"},   {Stage::kPolish, "polish"}, {Stage::kLocal, "local"},
};

// The keys the history writes itself; the problem's fields use none of them.
constexpr const char* kOwnKeys[] = {"stage", "island", "index", "z", "elapsed"};

// A number, or null: a value that was not finite when it was written (nlohmann writes
// NaN and infinity as null), read back as NaN.
bool IsNumberOrNull(const nlohmann::json& v) { return v.is_number() || v.is_null(); }
double NumberOrNaN(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

bool IsNumberArray(const nlohmann::json& array) { return std::all_of(array.begin(), array.end(), IsNumberOrNull); }

std::vector<double> NumbersOf(const nlohmann::json& array) {
  std::vector<double> out;
  out.reserve(array.size());
  for (const nlohmann::json& v : array) out.push_back(NumberOrNaN(v));
  return out;
}

// A whole number that fits Int (and long): a cast of a larger one is undefined.
template <typename Int>
bool FitsWholeNumber(const nlohmann::json& v) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned())
    return v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<Int>::max());
  const std::int64_t x = v.get<std::int64_t>();
  return x >= std::numeric_limits<Int>::min() && x <= std::numeric_limits<Int>::max();
}

// A key field (island, index), refused when it is no whole number of its type.
template <typename Int>
Int WholeNumber(const nlohmann::json& line, const char* key) {
  const nlohmann::json& v = line.at(key);
  if (!FitsWholeNumber<Int>(v)) throw RecordError(std::string("\"") + key + "\" is not a whole number in range");
  return static_cast<Int>(v.get<std::int64_t>());
}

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

const char* StageName(Stage stage) { return NameOf(kStageNames, stage); }

nlohmann::json FieldsToJson(const RecordFields& fields) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : fields.numbers) j[name] = value;
  for (const auto& [name, value] : fields.integers) j[name] = value;
  for (const auto& [name, value] : fields.lists) j[name] = value;
  for (const auto& [name, value] : fields.tables) j[name] = value;
  for (const auto& [name, value] : fields.groups) j[name] = value;
  return j;
}

RecordFields FieldsFromJson(const nlohmann::json& object) {
  if (!object.is_object()) throw RecordError("a record is not a JSON object");
  RecordFields fields;
  for (const auto& [name, value] : object.items()) {
    if (FitsWholeNumber<long>(value)) {
      fields.integers[name] = value.get<long>();
    } else if (value.is_number() || value.is_null()) {
      fields.numbers[name] = NumberOrNaN(value);
    } else if (value.is_array() && IsNumberArray(value)) {
      fields.lists[name] = NumbersOf(value);
    } else if (value.is_array() && std::all_of(value.begin(), value.end(), [](const nlohmann::json& row) {
                 return row.is_array() && IsNumberArray(row);
               })) {
      std::vector<RecordFields::Row>& table = fields.tables[name];
      for (const nlohmann::json& row : value) table.push_back(NumbersOf(row));
    } else if (value.is_object() && std::all_of(value.begin(), value.end(), IsNumberOrNull)) {
      RecordFields::Group& group = fields.groups[name];
      for (const auto& [key, number] : value.items()) group[key] = NumberOrNaN(number);
    } else {
      throw RecordError("field \"" + name + "\" is not a number, a list, a table or a group of numbers");
    }
  }
  return fields;
}

nlohmann::json RecordToJson(const EvaluationRecord& r) {
  for (const char* own : kOwnKeys) {
    if (r.fields.Has(own)) throw std::logic_error(std::string("RecordToJson: a problem's field is named ") + own);
  }
  nlohmann::json line = FieldsToJson(r.fields);
  line["stage"] = StageName(r.key.stage);
  line["island"] = r.key.island;
  line["index"] = r.key.index;
  line["z"] = std::vector<double>(r.z.data(), r.z.data() + r.z.size());
  line["elapsed"] = FiniteOrNull(r.elapsed);
  return line;
}

EvaluationRecord RecordFromJson(const nlohmann::json& j) {
  EvaluationRecord r;
  const std::string stage = j.at("stage").get<std::string>();
  const std::optional<Stage> known = ValueOf(kStageNames, stage);
  if (!known) throw RecordError("stage \"" + stage + "\" is none of " + NamesOf(kStageNames));
  r.key.stage = *known;
  r.key.island = WholeNumber<int>(j, "island");
  r.key.index = WholeNumber<long>(j, "index");
  const std::vector<double> z = j.at("z").get<std::vector<double>>();
  r.z = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  if (const auto it = j.find("elapsed"); it != j.end() && it->is_number()) r.elapsed = it->get<double>();
  nlohmann::json fields = j;
  for (const char* own : kOwnKeys) fields.erase(own);
  r.fields = FieldsFromJson(fields);
  return r;
}

long HistoryFile::Load(const std::string& path, const nlohmann::json& identity) {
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
          if (difference.rfind("arithmetic:", 0) == 0) {
            throw HistoryMismatch(path + " was written on a CPU whose arithmetic gives other bits (" + difference +
                                  "); resume it on a CPU of its class, or tune afresh into another directory");
          }
          throw HistoryMismatch(path + " was written for another config (" + difference +
                                "); resume it with its own config, or tune afresh into another directory");
        }
        valid_bytes = offset;
        continue;
      }
      EvaluationRecord r = RecordFromJson(parsed);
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
    throw HistoryMismatch(path +
                          ": has no header naming the config it was written for (a history of an older "
                          "tstune, or not a tstune history); tune afresh into another directory");
  }
  return valid_bytes;
}

HistoryFile::HistoryFile(const std::string& path, bool resume, const nlohmann::json& identity) : path_(path) {
  const long valid_bytes = resume ? Load(path, identity) : 0;
  // Append mode: every write lands at the end, whoever else has the file open.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | (resume ? 0 : O_TRUNC), 0644);
  if (fd_ < 0) throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  // Cut a torn tail so that appended lines start on a line of their own.
  if (resume && ::ftruncate(fd_, valid_bytes) != 0)
    throw IoError(path + ": cannot truncate (" + std::strerror(errno) + ")");
  if (!identity.is_null() && valid_bytes == 0) {
    const std::string header = nlohmann::json{{"header", {{"identity", identity}}}}.dump() + "\n";
    if (::write(fd_, header.data(), header.size()) != static_cast<ssize_t>(header.size())) {
      throw IoError(path + ": cannot write the header (" + std::strerror(errno) + ")");
    }
  }
}

HistoryFile::~HistoryFile() {
  if (fd_ >= 0) ::close(fd_);
}

const EvaluationRecord* HistoryFile::Find(const EvaluationKey& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = records_.find(key);
  return it == records_.end() ? nullptr : &it->second;
}

double HistoryFile::LargestElapsed(Stage stage) const {
  std::lock_guard<std::mutex> lock(mutex_);
  double largest = 0.0;
  for (const auto& [key, record] : records_) {
    if (key.stage == stage && record.elapsed > largest) largest = record.elapsed;
  }
  return largest;
}

void HistoryFile::Append(const EvaluationRecord& record) {
  const std::string line = RecordToJson(record).dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n <= 0) throw IoError(path_ + ": cannot append (" + std::strerror(errno) + ")");
    done += static_cast<size_t>(n);
  }
}

}  // namespace tstune
