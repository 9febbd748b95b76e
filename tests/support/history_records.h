// A history's records without their wall-clock field, sorted: what must not depend on
// timing, the thread count or the rank count (the line order follows which island's
// batch finished first; the records themselves must not differ).
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/temp_dir.h"

namespace tstune::test {

inline std::vector<std::string> HistoryRecords(const std::filesystem::path& history) {
  std::vector<std::string> lines;
  for (const std::string& line : TextLines(FileText(history))) {
    nlohmann::json record = nlohmann::json::parse(line);
    record.erase("elapsed");
    lines.push_back(record.dump());
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

}  // namespace tstune::test
