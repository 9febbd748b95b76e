// tstune tune CONFIG [--budget N] [--seed S] [--threads T] [--out DIR] [--set P=V]...
// tstune tune --resume DIR [--threads T]
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/ranks.h"
#include "cli/report.h"
#include "cli/run_directory.h"
#include "cli/run_lock.h"
#include "cli/tune_request.h"
#include "tstune/io/config.h"
#include "tstune/io/file_digest.h"
#include "tstune/io/history_file.h"
#include "tstune/io/json_file.h"
#include "tstune/io/serialization.h"
#include "tstune/io/tuner_report.h"
#include "tstune/io/tuning_config.h"
#include "tstune/model/urdf_chain.h"
#include "tstune/optim/tuner.h"
#include "tstune/tuning/tuning_cost.h"

namespace tstune::cli {
namespace {

std::atomic<bool> g_interrupted{false};

void OnSignal(int) { g_interrupted = true; }

using TuneArgs = TuneRequest;

// The command's lines on stdout, unless the request is quiet (an embedding program's).
[[gnu::format(printf, 2, 3)]] void Say(const TuneArgs& args, const char* format, ...) {
  if (args.quiet) return;
  va_list values;
  va_start(values, format);
  std::vprintf(format, values);
  va_end(values);
  std::fflush(stdout);
}

nlohmann::json EvaluationToJson(const Evaluation& evaluation) {
  const CostEvaluation& e = CostDetail(evaluation);
  nlohmann::json terms = nlohmann::json::object();
  for (int k = 0; k < kNumCostTerms; ++k) terms[CostTermNames()[k]] = e.terms[k];
  return {{"cost", e.cost},           {"terms", terms},         {"constraints", e.constraints},
          {"feasible", e.feasible()}, {"failures", e.failures}, {"nonconverged", e.nonconverged}};
}

// A whole number flag, exactly as written: no sign, no fraction, no silent wrap-around.
long WholeNumberFlag(const std::string& flag, const std::string& text, long min, long max) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  const long value = digits ? std::stol(text) : -1;
  if (!digits || value < min || value > max) {
    throw ConfigError(flag + " = " + text + ": must be a whole number from " + std::to_string(min) + " to " +
                      std::to_string(max));
  }
  return value;
}

// The run's own config on resume; else the file with the flags applied as overrides.
struct ResolvedRun {
  Config config;
  TuningSettings settings;
  nlohmann::json resolved;
  RunDirectory dir;
  std::string urdf_source;  // a URDF arm's file, copied into a fresh run ("" otherwise)
};

// A run directory holds its arm's URDF beside config.json, as arm.urdf (a fixed name: the
// source's own could be config.json), so that the run can be resumed, replayed and
// reported from anywhere: the resolved config names the copy.
constexpr const char* kRunUrdf = "arm.urdf";
void KeepUrdfWithRun(ResolvedRun* run) {
  run->urdf_source = UrdfPathOf(run->resolved["arm"], run->config.base_dir);
  if (run->urdf_source.empty()) return;
  run->resolved["arm"]["urdf"] = kRunUrdf;
}

ResolvedRun ResolveRun(const TuneArgs& args) {
  const bool resume = !args.resume.empty();
  if (resume && (!args.overrides.empty() || !args.budget.empty() || !args.seed.empty() || !args.out.empty())) {
    throw ConfigError("--resume: takes only --threads (the run's own config.json fixes the rest)");
  }
  if (resume && args.document) throw ConfigError("resume: takes no config (the run's own config.json fixes it)");
  if (!resume && args.config.empty() && !args.document) throw ConfigError("config: is required (or --resume DIR)");
  std::vector<std::string> overrides = args.overrides;
  if (!args.budget.empty()) {
    const long budget = WholeNumberFlag("--budget", args.budget, 1, kMaxEvaluations);
    overrides.push_back("tuning.global.evaluations=" + std::to_string(budget));
  }
  if (!args.seed.empty()) {
    const long seed = WholeNumberFlag("--seed", args.seed, 0, std::numeric_limits<long>::max());
    overrides.push_back("tuning.seed=" + std::to_string(seed));
  }
  ResolvedRun run;
  run.config = args.document
                   ? ResolveConfig(*args.document, args.base_dir, overrides, &run.resolved)
                   : LoadConfig(resume ? args.resume + "/config.json" : args.config, "", overrides, &run.resolved);
  run.settings = ParseTuningSettings(run.config);
  CheckNormalizer(run.config, run.settings);
  run.resolved["tuning"] = TuningSettingsToJson(run.settings);
  KeepUrdfWithRun(&run);
  if (resume) {
    run.dir.path = args.resume;
    run.dir.replay = true;
  } else {
    run.dir = ChooseRunDirectory(run.config.name, run.resolved, args.out);
    if (run.dir.replay) {
      Say(args, "%s holds a run of this same config and seed: replaying it (choose another --out for a fresh run)\n",
          run.dir.path.c_str());
    } else if (!run.dir.moved_from.empty()) {
      Say(args, "%s holds a run of another config: this one goes to %s\n", run.dir.moved_from.c_str(),
          run.dir.path.c_str());
    }
  }
  return run;
}

// The cost's terms are normalised by the baseline's metrics, or the normalizer's
// (tuning.normalize_by): a run of them that does not converge normalises by floors.
void WarnAboutBaseline(const Config& config, const TuningSettings& settings, const TuningCost& cost) {
  const bool normalizer = settings.cost.normalizer.has_value();
  for (size_t s = 0; s < config.scenarios.size(); ++s) {
    const Metrics& b = cost.normalizers()[s];
    if (b.status != SimulationStatus::kCompleted || std::isinf(b.sync_spread)) {
      std::fprintf(stderr, "tstune: warning: the %s %s on scenario %s: its terms are normalised by floors\n",
                   normalizer ? "normalizer's gains (tuning.normalize_by)" : "baseline gains",
                   b.status != SimulationStatus::kCompleted ? "diverge" : "leave a joint unconverged",
                   config.scenarios[s].name.c_str());
    }
  }
}

nlohmann::json SummaryToJson(const TuningSettings& settings, SimulationEngine engine, const RankContext& ranks,
                             const TunerSummary& summary) {
  nlohmann::json json = {
      {"seed", settings.tuner.seed},
      {"threads", ranks.threads},
      {"ranks", ranks.ranks},
      {"engine", SimulationEngineToString(engine)},  // like threads and ranks, it changes no result
      {"interrupted", summary.interrupted},
      {"global", StageSummaryToJson(summary.global)},
      {"local", StageSummaryToJson(summary.local)},
      {"baseline", EvaluationToJson(summary.initial)},
      {"result", EvaluationToJson(summary.best)},
      // From where the local stage started: the polish stage's best (which holds the
      // global best it started from), or the global stage's.
      {"local_improvement",
       summary.local.ran()
           ? nlohmann::json((summary.polish.ran() ? summary.polish : summary.global).best_cost - summary.best.cost)
           : nlohmann::json()}};
  // Only when it ran: a run too small for it writes the summary it wrote before it existed.
  if (summary.polish.ran()) json["polish"] = StageSummaryToJson(summary.polish);
  if (summary.screen.ran()) {
    json["screen"] = StageSummaryToJson(summary.screen);
    json["screen"]["cost_ratio"] = summary.screen_cost_ratio;
    json["screen_full"] = StageSummaryToJson(summary.screen_full);
  }
  json.update(BuildStamp());
  return json;
}

nlohmann::json GainsFileToJson(const ResolvedRun& run, const TuningCost& cost, const TunerSummary& summary,
                               const Gains& tuned, const std::vector<Metrics>& after) {
  const Config& config = run.config;
  nlohmann::json scenarios = nlohmann::json::array();
  for (size_t s = 0; s < config.scenarios.size(); ++s) {
    scenarios.push_back({{"name", config.scenarios[s].name},
                         {"baseline", MetricsToJson(cost.baseline()[s])},
                         {"tuned", MetricsToJson(after[s])}});
  }
  nlohmann::json gains = {{"controller", ControlLawToString(config.controller.law())},
                          {"gains", GainsToJson(tuned)},
                          {"baseline_gains", GainsToJson(config.controller.gains)},
                          {"config_name", config.name},
                          {"seed", run.settings.tuner.seed},
                          {"cost", {{"baseline", summary.initial.cost}, {"tuned", summary.best.cost}}},
                          {"feasible", summary.best.feasible()},
                          {"scenarios", scenarios}};
  gains.update(GainFactsToJson(tuned, config.scenario.initial_observer_error.norm()));
  gains.update(BuildStamp());
  return gains;
}

// Every evaluation answered from the history.
bool AllReplayed(const TunerSummary& summary) {
  return summary.screen.replayed == summary.screen.evaluations &&
         summary.screen_full.replayed == summary.screen_full.evaluations &&
         summary.global.replayed == summary.global.evaluations &&
         summary.polish.replayed == summary.polish.evaluations && summary.local.replayed == summary.local.evaluations &&
         !summary.interrupted;
}

// All replayed, and the outputs of that run all there (report.md too, unless none is
// asked for): a replay that would rewrite them only with this session's build stamp and
// replay counts (a committed run must replay without changing a tracked file).
bool NothingNew(const std::string& dir, const TunerSummary& summary, bool with_report) {
  return AllReplayed(summary) && std::filesystem::exists(dir + "/summary.json") &&
         std::filesystem::exists(dir + "/gains.json") && (!with_report || std::filesystem::exists(dir + "/report.md"));
}

// Creates and locks the run directory for this process (the lock lasts as long as the
// returned object), and writes the resolved config of a fresh run.
std::unique_ptr<RunLock> TakeRunDirectory(const ResolvedRun& run) {
  const std::string& dir = run.dir.path;
  CreateDirectories(dir);
  RefuseSymlinksIn(dir);
  // Every file the run writes, before any work (a FIFO history.jsonl would block the replay).
  for (const char* file : {"/config.json", "/history.jsonl", "/summary.json", "/gains.json", "/report.md"}) {
    CheckOutputFile(dir + file);
  }
  auto lock = std::make_unique<RunLock>(dir);
  // Chosen before the lock: another tstune may have finished a run there meanwhile.
  if (!run.dir.replay && std::filesystem::exists(dir + "/history.jsonl")) {
    throw ConfigError(dir +
                      ": another tstune wrote a run there meanwhile; run again to replay it or choose another --out");
  }
  if (!run.dir.replay) {
    if (!run.urdf_source.empty()) {
      const std::string copy = dir + "/" + kRunUrdf;
      if (std::filesystem::absolute(copy).lexically_normal() !=
          std::filesystem::absolute(run.urdf_source).lexically_normal()) {
        // The bytes the model was made of: the digest in the config says so.
        const std::string text = ReadUrdfText(run.urdf_source);
        if (DigestOf(text) != run.resolved["arm"].value("urdf_digest", "")) {
          throw ConfigError(run.urdf_source + ": changed while tstune read it; run again");
        }
        WriteFileAtomically(copy, text);
      }
    }
    WriteFileAtomically(dir + "/config.json", run.resolved.dump(2) + "\n");
  }
  return lock;
}

// What would replay a history the search refused, in the command line's terms.
std::string ReplayAdvice(HistoryMismatch::Advice advice) {
  switch (advice) {
    case HistoryMismatch::Advice::kSameProblemAndBuild:
      return "; resume with the run's own config.json, and a build whose search is the same (summary.json names the "
             "build that wrote the run)";
    case HistoryMismatch::Advice::kTheBuildThatWroteIt:
      return "; replay or resume it with that build (summary.json names it)";
    case HistoryMismatch::Advice::kAfreshOrExactResiduals:
      return "; search afresh with this build, or with tuning.local.residuals = \"cost\"";
    case HistoryMismatch::Advice::kNone: break;
  }
  return "";
}

// The history, checked against the resolved config: what every cost on record depends on.
std::unique_ptr<HistoryFile> OpenHistory(const TuneArgs& args, const ResolvedRun& run, const std::string& history) {
  if (run.dir.replay && !std::ifstream(history))
    throw ConfigError(history + ": cannot read the history to resume from");
  // What every cost on record depends on: the resolved config, and the CPUs that compute
  // the same bits (a replay on another class would differ).
  nlohmann::json identity = run.resolved;
  identity["arithmetic"] = ArithmeticClass();
  auto log = std::make_unique<HistoryFile>(history, run.dir.replay, identity);
  for (const std::string& warning : log->warnings()) std::fprintf(stderr, "tstune: warning: %s\n", warning.c_str());
  if (run.dir.replay) {
    // Before the stages' progress (stderr): what follows is a replay up to there.
    Say(args, "resuming: %zu evaluations on record; replaying them, then going on\n", log->recorded());
  }
  return log;
}

// The tuning itself, on rank 0 (or the only process): the search, the history and every output.
int LeadTune(const TuneArgs& args, const ResolvedRun& run, const RankContext& ranks, TuneOutcome* outcome) {
  const Config& config = run.config;
  const TuningSettings& settings = run.settings;
  const std::string& dir = run.dir.path;
  const int threads = ranks.threads;

  const std::unique_ptr<RunLock> lock = TakeRunDirectory(run);

  const std::string ranks_text = ranks.ranks > 1 ? " over " + std::to_string(ranks.ranks) + " MPI ranks" : "";
  Say(args, "tstune tune: %s, %zu scenario(s), %d gains, seed %llu, %d thread(s)%s, output %s\n", config.name.c_str(),
      config.scenarios.size(), static_cast<int>(settings.parameters.size()),
      static_cast<unsigned long long>(settings.tuner.seed), threads, ranks_text.c_str(), dir.c_str());
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, threads, &ranks.dispatcher, config.engine);
  WarnAboutBaseline(config, settings, cost);
  const std::string history = dir + "/history.jsonl";
  const std::unique_ptr<HistoryFile> log = OpenHistory(args, run, history);

  // An embedding program's interrupt and progress, or the command's signal handlers and line.
  if (!args.interrupt) {
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
  }
  ProgressLine progress(stderr);
  TunerOptions options = settings.tuner;
  options.threads = threads;
  options.history = log.get();
  options.interrupt = args.interrupt ? args.interrupt : &g_interrupted;
  options.progress = args.progress ? args.progress : [&](const TunerProgress& p) { progress.Update(p); };
  TunerSummary summary;
  try {
    Tune(options, cost, &summary);
  } catch (const HistoryMismatch& e) {
    throw HistoryMismatch(history + ": " + e.what() + ReplayAdvice(e.advice()), e.advice());
  }
  if (!args.progress) progress.Finish();

  const bool keep_outputs = NothingNew(dir, summary, !args.no_report);
  const nlohmann::json summary_json = SummaryToJson(settings, config.engine, ranks, summary);
  if (!keep_outputs) WriteFileAtomically(dir + "/summary.json", summary_json.dump(2) + "\n");
  if (outcome) {
    *outcome = {dir, keep_outputs ? LoadJsonFile(dir + "/summary.json") : summary_json, nlohmann::json(),
                summary.interrupted, AllReplayed(summary)};
  }
  if (summary.interrupted) {
    if (!args.quiet) {
      std::fprintf(stderr, "tstune: interrupted; nothing is lost: continue with tstune tune --resume %s\n",
                   dir.c_str());
    }
    return kExitInterrupted;
  }
  const Gains tuned = space.ToGains(summary.best_z);
  const std::vector<Metrics> after = cost.MetricsFor(tuned, threads);
  const nlohmann::json gains_json = GainsFileToJson(run, cost, summary, tuned, after);
  if (!keep_outputs) WriteFileAtomically(dir + "/gains.json", gains_json.dump(2) + "\n");
  if (outcome) outcome->gains = keep_outputs ? LoadJsonFile(dir + "/gains.json") : gains_json;
  Say(args, "\n%s\n\n", BriefReport(summary).c_str());
  Say(args, "%s", FormatBeforeAfter(config.scenarios, cost.baseline(), after).c_str());
  if (keep_outputs) {
    Say(args, "\nevery evaluation replayed from %s: its outputs are kept as they are\n", history.c_str());
    return kExitOk;
  }
  Say(args, "\nwrote %s/{config.json, gains.json, summary.json, history.jsonl}\n", dir.c_str());
  if (!args.no_report) {
    const std::string report = WriteReport(dir);
    Say(args, "wrote %s\n", report.c_str());
  }
  return kExitOk;
}

}  // namespace

int RunTune(const TuneArgs& args, TuneOutcome* outcome) {
  ResolvedRun run;
  auto prepare = [&] {
    run = ResolveRun(args);
    RankWork work{TuningCost::Cases(run.config.arm, run.config.controller, run.config.scenarios, run.config.metrics,
                                    run.config.engine),
                  ""};
    work.fingerprint = RankFingerprint({run.resolved}, work.cases.size());
    return work;
  };
  return RunOnRanks(args.threads, prepare,
                    [&](const RankContext& ranks) { return LeadTune(args, run, ranks, outcome); });
}

std::function<int()> AddTuneCommand(CLI::App* app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app->add_subcommand(
      "tune", "Tune the gains: global search (RBF surrogate and NLopt islands), then optional Ceres refinement");
  cmd->add_option("config", args->config, "Config file (JSON) with an optional \"tuning\" section");
  AddOverridesOption(cmd, &args->overrides);
  AddEngineOption(cmd, &args->overrides);
  cmd->add_option("--budget", args->budget, "Total evaluations, all stages together (tuning.global.evaluations)");
  cmd->add_option("--seed", args->seed, "Seed of every random choice (tuning.seed)");
  AddThreadsOption(cmd, &args->threads);
  cmd->add_option("--out", args->out, "Run directory (default tuning_runs/<config name>)");
  cmd->add_option("--resume", args->resume, "Continue an interrupted run in DIR");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.md and plots");
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunTune(*args); }) : -1; };
}

}  // namespace tstune::cli
