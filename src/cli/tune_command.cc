// tstune tune CONFIG [--budget N] [--seed S] [--threads T] [--out DIR] [--set P=V]...
// tstune tune --resume DIR [--threads T]
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/report.h"
#include "io/atomic_file.h"
#include "io/json_reader.h"
#include "tstune/io/config.h"
#include "tstune/tuning/tuning_cost.h"
#include "tstune/optim/history.h"
#include "tstune/optim/tuner.h"
#include "tstune/io/tuning_config.h"

namespace tstune::cli {
namespace {

std::atomic<bool> g_interrupted{false};

void OnSignal(int) { g_interrupted = true; }

struct TuneArgs {
  std::string config;
  std::vector<std::string> overrides;
  long budget = 0;
  long seed = -1;
  int threads = 0;
  std::string out;
  std::string resume;
  bool no_report = false;
};

nlohmann::json StageToJson(const StageSummary& s) {
  return {{"termination", s.termination},
          {"evaluations", s.evaluations},
          {"replayed", s.replayed},
          {"best_cost", std::isfinite(s.best_cost) ? nlohmann::json(s.best_cost) : nlohmann::json()},
          {"wall_time", s.wall_time}};
}

nlohmann::json EvaluationToJson(const Evaluation& evaluation) {
  const CostEvaluation& e = CostDetail(evaluation);
  nlohmann::json terms = nlohmann::json::object();
  for (int k = 0; k < kNumCostTerms; ++k) terms[CostTermNames()[k]] = e.terms[k];
  return {{"cost", e.cost}, {"terms", terms}, {"constraints", e.constraints},
          {"feasible", e.feasible()}, {"failures", e.failures}, {"nonconverged", e.nonconverged}};
}

// The tuner's options from the config's tuning settings (the cost's own settings went to
// the TuningCost).
TunerOptions ToTunerOptions(const TuningSettings& settings) {
  TunerOptions options;
  options.algorithm = settings.algorithm;
  options.evaluations = settings.evaluations;
  options.time_limit = settings.time_limit;
  options.islands = settings.islands;
  options.seed = settings.seed;
  options.local = settings.local;
  options.local_iterations = settings.local_iterations;
  options.fd_step = settings.fd_step;
  return options;
}

nlohmann::json SummaryToJson(const TuningSettings& settings, int threads, const TunerSummary& summary) {
  return {
      {"seed", settings.seed},
      {"threads", threads},
      {"interrupted", summary.interrupted},
      {"global", StageToJson(summary.global)},
      {"local", StageToJson(summary.local)},
      {"baseline", EvaluationToJson(summary.initial)},
      {"result", EvaluationToJson(summary.best)},
      {"local_improvement",
       summary.local.termination == "not run" ? nlohmann::json()
                                              : nlohmann::json(summary.global.best_cost - summary.best.cost)}};
}


// The scenarios on which the baseline gives no finite normaliser.
void WarnAboutTheBaseline(const Config& config, const TuningCost& cost) {
  for (size_t s = 0; s < config.scenarios.size(); ++s) {
    const Metrics& b = cost.baseline()[s];
    if (b.status != SimulationStatus::kCompleted || std::isinf(b.sync_spread)) {
      std::fprintf(stderr, "tstune: warning: the baseline gains %s on scenario %s: its terms are normalised by floors\n",
                   b.status != SimulationStatus::kCompleted ? "diverge" : "leave a joint unconverged",
                   config.scenarios[s].name.c_str());
    }
  }
}

// gains.json: the tuned gains, the baseline's, costs, and metrics before and after.
nlohmann::json GainsFileJson(const Config& config, const TuningSettings& settings, const TuningCost& cost,
                             const TunerSummary& summary, const Gains& tuned, const std::vector<Metrics>& after) {
  nlohmann::json scenarios = nlohmann::json::array();
  for (size_t s = 0; s < config.scenarios.size(); ++s) {
    scenarios.push_back({{"name", config.scenarios[s].name},
                         {"baseline", MetricsToJson(cost.baseline()[s])},
                         {"tuned", MetricsToJson(after[s])}});
  }
  nlohmann::json gains = {{"controller", ControlLawToString(config.controller.law)},
                          {"gains", GainsToJson(tuned)},
                          {"baseline_gains", GainsToJson(config.controller.gains)},
                          {"config_name", config.name},
                          {"seed", settings.seed},
                          {"cost", {{"baseline", summary.initial.cost}, {"tuned", summary.best.cost}}},
                          {"feasible", summary.best.feasible()},
                          {"scenarios", scenarios}};
  gains.update(GainFactsToJson(tuned, config.scenario.initial_observer_error.norm()));
  gains.update(BuildStamp());
  return gains;

}

// The directory of a new run (not --resume) in *dir; true when it already holds a run of
// this very config, to be replayed.
bool ChooseRunDirectory(const TuneArgs& args, const std::string& name, const nlohmann::json& resolved,
                        std::string* dir) {
  // A directory that already holds a run of this very config (a committed run, say) is
  // replayed from its history: the same result, without simulating what is on record.
  // Another config's run is never touched: with --out that is an error; by default the
  // run goes to the first free tuning_runs/<name>-<k>.
  auto holds_run = [](const std::string& d) { return std::filesystem::exists(d + "/history.jsonl"); };
  auto same_config = [&](const std::string& d) {
    try {
      return LoadJsonFile(d + "/config.json") == resolved;
    } catch (const ConfigError&) {
      return false;
    }
  };
  const std::string base = "tuning_runs/" + name;
  *dir = args.out.empty() ? base : args.out;
  for (int k = 2; args.out.empty() && holds_run(*dir) && !same_config(*dir); ++k) {
    *dir = base + "-" + std::to_string(k);
  }
  if (holds_run(*dir)) {
    if (!same_config(*dir)) {
      throw ConfigError("--out " + *dir + ": already holds a tuning run of another config; continue it with --resume " +
                        *dir + " or choose another --out");
    }
    std::printf("%s holds a run of this same config and seed: replaying it (choose another --out for a fresh run)\n",
                dir->c_str());
    return true;
  }
  if (*dir != (args.out.empty() ? base : args.out)) {
    std::printf("%s holds a run of another config: this one goes to %s\n", base.c_str(), dir->c_str());
  }
  return false;
}

// The command's steps in order (arguments, config, run directory, cost, search, outputs);
// the longer ones are the helpers above.
int RunTune(const TuneArgs& args) {
  const bool resume = !args.resume.empty();
  if (resume && (!args.overrides.empty() || args.budget > 0 || args.seed >= 0 || !args.out.empty())) {
    throw ConfigError("--resume: takes only --threads (the run's own config.json fixes the rest)");
  }
  if (!resume && args.config.empty()) throw ConfigError("config: is required (or --resume DIR)");
  if (args.budget < 0) throw ConfigError("--budget = " + std::to_string(args.budget) + ": must be >= 1");

  // The run's own config on resume; else the file with the flags applied as overrides.
  std::vector<std::string> overrides = args.overrides;
  if (args.budget > 0) overrides.push_back("tuning.global.evaluations=" + std::to_string(args.budget));
  if (args.seed >= 0) overrides.push_back("tuning.seed=" + std::to_string(args.seed));
  nlohmann::json resolved;
  const Config config = LoadConfig(resume ? args.resume + "/config.json" : args.config, "", overrides, &resolved);
  const TuningSettings settings = ParseTuningSettings(config.tuning);
  resolved["tuning"] = TuningSettingsToJson(settings);
  std::string dir = args.resume;
  const bool replay = resume || ChooseRunDirectory(args, config.name, resolved, &dir);
  const int threads = ResolveThreads(args.threads);

  CreateDirectories(dir);
  if (!replay) WriteFileAtomically(dir + "/config.json", resolved.dump(2) + "\n");

  std::printf("tstune tune: %s, %zu scenario(s), %d gains, seed %llu, %d thread(s), output %s\n",
              config.name.c_str(), config.scenarios.size(), static_cast<int>(settings.parameters.size()),
              static_cast<unsigned long long>(settings.seed), threads, dir.c_str());
  std::fflush(stdout);
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, threads);
  WarnAboutTheBaseline(config, cost);
  const std::string history = dir + "/history.jsonl";
  if (replay && !std::ifstream(history)) throw ConfigError(history + ": cannot read the history to resume from");
  EvaluationLog log(history, replay);
  if (replay) std::printf("resuming: %zu evaluations on record\n", log.recorded());

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ProgressLine progress(stderr);
  TunerOptions options = ToTunerOptions(settings);
  options.threads = threads;
  options.log = &log;
  options.interrupt = &g_interrupted;
  options.progress = [&](const TunerProgress& p) { progress.Update(p); };
  TunerSummary summary;
  Tune(options, cost, &summary);
  progress.Finish();

  nlohmann::json summary_json = SummaryToJson(settings, threads, summary);
  summary_json.update(BuildStamp());
  WriteFileAtomically(dir + "/summary.json", summary_json.dump(2) + "\n");
  if (summary.interrupted) {
    std::fprintf(stderr, "tstune: interrupted; nothing is lost: continue with tstune tune --resume %s\n",
                 dir.c_str());
    return 130;
  }

  const Gains tuned = space.ToGains(summary.best_z);
  const std::vector<Metrics> after = cost.MetricsFor(tuned, threads);
  WriteFileAtomically(dir + "/gains.json", GainsFileJson(config, settings, cost, summary, tuned, after).dump(2) + "\n");
  std::printf("\n%s\n\n", summary.BriefReport().c_str());
  std::printf("%s", FormatBeforeAfter(config.scenarios, cost.baseline(), after).c_str());
  std::printf("\nwrote %s/{config.json, gains.json, summary.json, history.jsonl}\n", dir.c_str());
  if (!args.no_report) {
    const std::string report = WriteReport(dir);
    std::printf("wrote %s\n", report.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> AddTuneCommand(CLI::App* app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app->add_subcommand("tune", "Tune the gains: NLopt global search, then Ceres refinement");
  cmd->add_option("config", args->config, "Config file (JSON) with an optional \"tuning\" section");
  AddOverridesOption(cmd, &args->overrides);
  cmd->add_option("--budget", args->budget, "Global-stage evaluations (tuning.global.evaluations)");
  cmd->add_option("--seed", args->seed, "Seed of every random choice (tuning.seed)");
  AddThreadsOption(cmd, &args->threads);
  cmd->add_option("--out", args->out, "Run directory (default tuning_runs/<config name>)");
  cmd->add_option("--resume", args->resume, "Continue an interrupted run in DIR");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.md and plots");
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunTune(*args); }) : -1; };
}

}  // namespace tstune::cli
