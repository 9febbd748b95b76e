// tstune compare-laws: every law tuned on the config's cost with the same budget, the same
// scenarios and the same constraints, each an ordinary run directory DIR/<law>, and
// DIR/report.md (laws_report.h).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/laws_report.h"
#include "cli/progress.h"
#include "cli/run_directory.h"
#include "cli/tune_request.h"
#include "tstune/io/config.h"
#include "tstune/io/json_file.h"
#include "tstune/io/serialization.h"
#include "tstune/io/tuning_config.h"
#include "tstune/parallel/mpi_world.h"
#include "tstune/sim/simulation_case.h"

namespace tstune::cli {
namespace {

// A neural_blf law whose default kb would not hold at t = 0 starts at this times the
// largest initial error.
constexpr double kBarrierStart = 1.2;

struct CompareLawsArgs {
  std::string config;
  std::string laws;  // "a,b,c"; empty: every law
  std::vector<std::string> overrides;
  std::string budget;
  std::string seed;
  int threads = 0;
  std::string out;
};

std::vector<ControlLaw> ParseLaws(const std::string& text) {
  if (text.empty()) return AllControlLaws();
  std::vector<ControlLaw> laws;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    ControlLaw law;
    if (!StringToControlLaw(name, &law)) {
      throw ConfigError("--laws: \"" + name + "\": must be one of: " + ControlLawNames());
    }
    for (ControlLaw seen : laws) {
      if (seen == law) throw ConfigError("--laws: \"" + name + "\" appears twice");
    }
    laws.push_back(law);
  }
  if (laws.empty()) throw ConfigError("--laws: names no law");
  return laws;
}

// The constraint relative to the baseline made absolute once: the time-synchronized
// baseline's worst peak torque over the scenarios times the config's factor, so that every
// law has the same torque budget (each law's own baseline would give each its own). The
// cost's terms are normalised by that baseline too (tuning.normalize_by).
std::vector<std::string> SharedConstraints(const Config& config, const TuningSettings& settings) {
  std::vector<std::string> overrides;
  const double factor = settings.constraints.torque_peak_max_relative;
  if (!(factor > 0.0)) return overrides;
  if (config.controller.law() != ControlLaw::kTimeSynchronized) {
    throw ConfigError("controller.law = " + std::string(ControlLawToString(config.controller.law())) +
                      ": compare-laws measures tuning.constraints.torque_peak_max_relative against the "
                      "time_synchronized baseline: give the config that law (its gains are the baseline)");
  }
  double peak = 0.0;
  for (const SimulationCase& c :
       MakeCases(config.arm, config.controller, config.scenarios, config.metrics, config.engine)) {
    peak = std::max(peak, RunCase(c, config.controller.gains).torque_peak.maxCoeff());
  }
  if (!(peak > 0.0)) throw ConfigError("tuning.constraints.torque_peak_max_relative: the baseline's peak torque is 0");
  double absolute = factor * peak;
  if (settings.constraints.torque_peak_max > 0.0) absolute = std::min(absolute, settings.constraints.torque_peak_max);
  std::ostringstream value;
  value.precision(17);
  value << absolute;
  overrides.push_back("tuning.constraints.torque_peak_max_relative=null");
  overrides.push_back("tuning.constraints.torque_peak_max=" + value.str());
  return overrides;
}

int RunCompareLaws(const CompareLawsArgs& args) {
  const std::vector<ControlLaw> laws = ParseLaws(args.laws);
  if (args.config.empty()) throw ConfigError("config: is required");
  std::vector<std::string> base = args.overrides;
  const Config config = LoadConfig(args.config, "", base, nullptr);
  const TuningSettings settings = ParseTuningSettings(config);
  const std::vector<std::string> shared = SharedConstraints(config, settings);
  const std::string normalize_by = nlohmann::json{{"law", ControlLawToString(config.controller.law())},
                                                  {"gains", GainsToJson(config.controller.gains)}}
                                       .dump();
  const std::string dir = args.out.empty() ? std::string(kRunRoot) + "/laws-" + config.name : args.out;
  if (args.out.empty()) RefuseLinkedDefault(dir);
  auto request_for = [&](ControlLaw law) {
    const std::string name = ControlLawToString(law);
    TuneRequest request;
    request.config = args.config;
    request.overrides = base;
    request.overrides.insert(request.overrides.end(), shared.begin(), shared.end());
    request.overrides.push_back("controller.law=" + name);
    if (GainNames(law) != GainNames(config.controller.law())) {
      // A law with other gain names starts from its own defaults (its untuned baseline),
      // with the config's observer gains, as the laws that keep the config's gains do.
      nlohmann::json gains = nlohmann::json::object();
      for (const LawParameter& p : ObserverParameters()) gains[p.name] = config.controller.gains[p.name];
      // The barrier must hold at t = 0: a kb at the default would be refused.
      const double floor = LargestInitialError(config.scenarios);
      if (law == ControlLaw::kNeuralBlf && Gains(law)["kb"] <= kBarrierStart * floor)
        gains["kb"] = kBarrierStart * floor;
      request.overrides.push_back("controller.gains=" + gains.dump());
    }
    if (!HasSurfaceGains(law)) request.overrides.push_back("tuning.constraints.settling_bound_max=null");
    request.overrides.push_back("name=" + config.name + "-" + name);
    // One cost for all: every law's terms normalised by the time-synchronized baseline's metrics.
    request.overrides.push_back("tuning.normalize_by=" + normalize_by);
    request.budget = args.budget;
    request.seed = args.seed;
    request.threads = args.threads;
    request.out = dir + "/" + name;
    return request;
  };
  // Every law's config is checked before the first is tuned: no comparison stops halfway
  // on a config one law refuses.
  for (ControlLaw law : laws) {
    const TuneRequest request = request_for(law);
    const Config checked = LoadConfig(request.config, "", request.overrides, nullptr);
    ParseTuningSettings(checked);
  }
  const bool lead = !CurrentWorld() || CurrentWorld()->is_lead();
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < laws.size(); ++k) {
    if (lead) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::string eta;
      if (k > 0) eta = ", about " + Duration(elapsed / k * (laws.size() - k)) + " left for the comparison";
      std::printf("[compare-laws] law %zu/%zu: %s%s\n", k + 1, laws.size(), ControlLawToString(laws[k]), eta.c_str());
      std::fflush(stdout);
    }
    const int code = RunTune(request_for(laws[k]));
    if (code != kExitOk) return code;
  }
  if (!lead) return kExitOk;
  WriteLawsReport(dir, laws, config.name);
  std::printf("\nwrote %s/report.md\n", dir.c_str());
  return kExitOk;
}

}  // namespace

std::function<int()> AddCompareLawsCommand(CLI::App* app) {
  auto args = std::make_shared<CompareLawsArgs>();
  CLI::App* cmd = app->add_subcommand(
      "compare-laws", "Tune every control law with the same budget on the config's cost and tabulate them");
  cmd->add_option("config", args->config, "Config file (JSON); its law's gains are the torque limit's baseline");
  cmd->add_option("--laws", args->laws, "Comma-separated laws (default: all)");
  AddOverridesOption(cmd, &args->overrides);
  AddEngineOption(cmd, &args->overrides);
  cmd->add_option("--budget", args->budget, "Evaluations per law (tuning.global.evaluations)");
  cmd->add_option("--seed", args->seed, "Seed of every law's tuning (tuning.seed)");
  AddThreadsOption(cmd, &args->threads);
  cmd->add_option("--out", args->out, "Directory of the comparison (default tuning_runs/laws-<config name>)");
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunCompareLaws(*args); }) : -1; };
}

}  // namespace tstune::cli
