#include "cli/run_directory.h"

#include <filesystem>

#include "tstune/errors.h"
#include "tstune/io/json_file.h"

namespace tstune {
namespace {

bool HoldsRun(const std::string& dir) { return std::filesystem::exists(dir + "/history.jsonl"); }

bool HoldsConfig(const std::string& dir, const nlohmann::json& resolved) {
  try {
    return LoadJsonFile(dir + "/config.json") == resolved;
  } catch (const ConfigError&) {
    return false;
  }
}

}  // namespace

RunDirectory ChooseRunDirectory(const std::string& name, const nlohmann::json& resolved_config,
                                const std::string& out) {
  const std::string base = "tuning_runs/" + name;
  RunDirectory run;
  run.path = out.empty() ? base : out;
  for (int k = 2; out.empty() && HoldsRun(run.path) && !HoldsConfig(run.path, resolved_config); ++k) {
    run.path = base + "-" + std::to_string(k);
  }
  if (run.path != (out.empty() ? base : out)) run.moved_from = base;
  if (HoldsRun(run.path)) {
    if (!HoldsConfig(run.path, resolved_config)) {
      throw ConfigError("--out " + run.path + ": already holds a tuning run of another config; continue it with " +
                        "--resume " + run.path + " or choose another --out");
    }
    run.replay = true;
  }
  return run;
}

}  // namespace tstune
