// What every tstune command shares: exit codes, error reporting, run metadata and the
// formatting of metric tables.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tstune/control/gains.h"
#include "tstune/io/config.h"
#include "tstune/parallel/job_dispatcher.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/simulation_case.h"

namespace CLI {
class App;
}

namespace tstune::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitCheckFailed = 1,    // tstune check: a threshold does not hold
  kExitBadInput = 2,       // config, flags, files: one line on stderr names the field and rule
  kExitInternal = 3,       // a bug: please report it
  kExitIo = 4,             // a file could not be read or written: the message names it and why
  kExitResource = 5,       // the machine refused threads or memory: the message says which
  kExitInterrupted = 130,  // tune: Ctrl-C or SIGTERM stopped the search; nothing is lost (--resume)
};

// Runs body, turning ConfigError into kExitBadInput, IoError into kExitIo, ResourceError
// (and running out of memory or threads) into kExitResource and any other exception into
// kExitInternal, each with one line on stderr.
int Guarded(const std::function<int()>& body);
// The same without printing: the exit code, and the one-line error in *error.
int ExitCodeOf(const std::function<int()>& body, std::string* error);
// The line Guarded prints for an error ExitCodeOf gave.
void PrintError(int code, const std::string& error);

// The number of simulations to run at once: requested when > 0, else one per core (under
// MPI, the host's cores shared by its ranks).
int ResolveThreads(int requested);

// Registers --set (repeatable dotted.path=value overrides) on a subcommand.
void AddOverridesOption(CLI::App* command, std::vector<std::string>* overrides);
// Registers --engine E on a subcommand, after AddOverridesOption: the override engine=E
// (tstune/sim/simulation_engine.h), applied after every --set.
void AddEngineOption(CLI::App* command, std::vector<std::string>* overrides);
// The most simulations a command runs at once (--threads).
constexpr int kMaxThreads = 1024;
// Registers --threads on a subcommand: 0..kMaxThreads, 0 or absent meaning one per core.
void AddThreadsOption(CLI::App* command, int* threads);

// {"tstune_version", "tstune_build", "tstune_arithmetic"}: which tool wrote an output, and
// the CPUs whose results it matches (ArithmeticClass, tstune/sim/simulation_engine.h).
nlohmann::json BuildStamp();

// One case per scenario of each config, in order: what RunScenarios runs.
std::vector<SimulationCase> ScenarioCases(const std::vector<Config>& configs);
// The metrics of every scenario of every config (each with its own gains), in one batch:
// result[c][s] is config c on its scenario s.
std::vector<std::vector<Metrics>> RunScenarios(const std::vector<Config>& configs, const JobDispatcher& dispatcher);

// The metadata every output file carries: tool version and the resolved config.
nlohmann::json RunMetadata(const nlohmann::json& resolved_config);

// The controller-side facts of a gain set: k1, k2 and the fixed-time bounds.
nlohmann::json GainFactsToJson(const Gains& gains, double initial_observer_error);

// A readable table of one run's metrics, one column per joint.
std::string FormatMetricsTable(const Metrics& metrics, const Gains& gains, const std::vector<std::string>& joints);

// Baseline against tuned metrics: per scenario for a few, mean and worst over many.
std::string FormatBeforeAfter(const std::vector<Scenario>& scenarios, const std::vector<Metrics>& baseline,
                              const std::vector<Metrics>& tuned);

// The headline numbers of one run, in the order the tables print them.
struct Headline {
  const char* label;
  double (*value)(const Metrics&);
};
const std::vector<Headline>& Headlines();

// Text for a Markdown table cell: '|' escaped.
std::string MarkdownCell(const std::string& text);

// "1.234e-05" style, or "inf" / "-" for infinite / NaN.
std::string FormatNumber(double value, int precision = 4);

}  // namespace tstune::cli
