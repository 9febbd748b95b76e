// tstune check CONFIG [--gains G.json] [--set P=V]... [--max-spread S] [--max-iae X]
//                     [--max-post-fault-error E] [--max-torque T] [--junit FILE]
// A CI gate: exit 0 when every threshold holds on every scenario, 1 when any fails,
// 2 for bad input. Thresholds come from the flags, else from the config's "check" object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/ranks.h"
#include "tstune/io/config.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {
namespace {

struct CheckArgs {
  std::string config, gains, junit;
  std::vector<std::string> overrides;
  // Unset unless given; NaN is the internal "not given" below, so a flag must be a finite number.
  std::optional<double> max_spread, max_iae, max_post_fault_error, max_torque;
  int threads = 0;  // 0: all cores
};

struct Threshold {
  std::string name;  // as in metrics.json
  double limit;
  double (*value)(const Metrics&);
};

struct Case {
  std::string scenario, metric;
  double value = 0.0, limit = 0.0;
  bool pass = false;
  std::string detail;
};

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string JUnit(const std::string& suite, const std::vector<Case>& cases, double seconds) {
  int failures = 0;
  for (const Case& c : cases) failures += !c.pass;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites tests=\"" << cases.size() << "\" failures=\"" << failures << "\">\n"
    << "  <testsuite name=\"" << XmlEscape(suite) << "\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" time=\"" << seconds << "\">\n";
  for (const Case& c : cases) {
    x << "    <testcase classname=\"" << XmlEscape(c.scenario) << "\" name=\"" << XmlEscape(c.metric)
      << " &lt;= " << FormatNumber(c.limit) << "\">";
    if (!c.pass) x << "<failure message=\"" << XmlEscape(c.detail) << "\"/>";
    x << "</testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

// About 70 lines, in order: thresholds from flags or the config, the simulations, the
// table, the JUnit file; each step is a few lines and reads the one before.
// The thresholds: flags first, then the config's "check" object.
std::vector<Threshold> Thresholds(const CheckArgs& args, const Config& config) {
  // A flag, checked here, or the config's value (checked when the config was read).
  auto pick = [&](const std::optional<double>& flag, const char* key, double from_config) {
    if (!flag) return from_config;
    const double v = *flag;
    if (!(std::isfinite(v) && v > 0.0)) {
      std::string name = std::string("--") + key;
      std::replace(name.begin(), name.end(), '_', '-');
      throw ConfigError(name + " = " + (std::isfinite(v) ? nlohmann::json(v).dump() : std::to_string(v)) +
                        ": must be a finite number > 0");
    }
    return v;
  };
  std::vector<Threshold> thresholds;
  const CheckThresholds& c = config.check_thresholds;
  const double spread = pick(args.max_spread, "max_spread", c.max_spread);
  const double iae = pick(args.max_iae, "max_iae", c.max_iae);
  const double fault = pick(args.max_post_fault_error, "max_post_fault_error", c.max_post_fault_error);
  const double torque = pick(args.max_torque, "max_torque", c.max_torque);
  if (!std::isnan(spread))
    thresholds.push_back({"sync_spread", spread, [](const Metrics& m) { return m.sync_spread; }});
  if (!std::isnan(iae)) thresholds.push_back({"iae_total", iae, [](const Metrics& m) { return m.TotalIae(); }});
  if (!std::isnan(fault)) {
    thresholds.push_back({"post_fault_max_error", fault, [](const Metrics& m) {
                            return std::isnan(m.post_fault_max_error) ? 0.0 : m.post_fault_max_error;
                          }});
  }
  if (!std::isnan(torque))
    thresholds.push_back({"torque_peak", torque, [](const Metrics& m) { return m.torque_peak.maxCoeff(); }});
  if (thresholds.empty()) {
    throw ConfigError(
        "check: no thresholds; give --max-spread, --max-iae, --max-post-fault-error or "
        "--max-torque, or a \"check\" object in the config");
  }
  return thresholds;
}

int RunChecks(const CheckArgs& args, const Config& config, const std::vector<Threshold>& thresholds,
              const JobDispatcher& dispatcher) {
  const auto start = std::chrono::steady_clock::now();
  const int count = static_cast<int>(config.scenarios.size());
  const std::vector<Metrics> metrics = RunScenarios({config}, dispatcher).front();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<Case> cases;
  for (int s = 0; s < count; ++s) {
    const Metrics& m = metrics[s];
    const bool completed = m.status == SimulationStatus::kCompleted;
    for (const Threshold& t : thresholds) {
      Case c{config.scenarios[s].name, t.name, t.value(m), t.limit, false, ""};
      // A run that diverged passes nothing; an infinite spread (never converged) fails.
      c.pass = completed && std::isfinite(c.value) && c.value <= c.limit;
      std::ostringstream why;
      why << t.name << " = " << FormatNumber(c.value) << " exceeds " << FormatNumber(c.limit);
      if (!completed)
        why.str(std::string("simulation ") + SimulationStatusToString(m.status) +
                " at t = " + FormatNumber(m.failure_time) + " s");
      c.detail = c.pass ? "" : why.str();
      cases.push_back(c);
    }
  }

  std::printf("tstune check: %s, %s law, %d scenario(s)\n\n", config.name.c_str(),
              ControlLawToString(config.controller.law()), count);
  std::printf("  %-24s %-22s %12s %12s  %s\n", "scenario", "metric", "value", "threshold", "result");
  int failures = 0;
  for (const Case& c : cases) {
    std::printf("  %-24s %-22s %12s %12s  %s\n", c.scenario.c_str(), c.metric.c_str(), FormatNumber(c.value).c_str(),
                FormatNumber(c.limit).c_str(), c.pass ? "pass" : "FAIL");
    failures += !c.pass;
  }
  std::printf("\n%zu checks, %d failed\n", cases.size(), failures);
  if (!args.junit.empty()) {
    WriteFileAtomically(args.junit, JUnit("tstune check " + config.name, cases, seconds));
  }
  return failures ? kExitCheckFailed : kExitOk;
}

int RunCheck(const CheckArgs& args) {
  Config config;
  std::vector<Threshold> thresholds;
  auto prepare = [&] {
    nlohmann::json resolved;
    config = LoadConfig(args.config, args.gains, args.overrides, &resolved);
    thresholds = Thresholds(args, config);
    if (!args.junit.empty()) CheckOutputFile(args.junit);  // before any simulation
    RankWork work{ScenarioCases({config}), ""};
    work.fingerprint = RankFingerprint({resolved}, work.cases.size());
    return work;
  };
  return RunOnRanks(args.threads, prepare,
                    [&](const RankContext& ranks) { return RunChecks(args, config, thresholds, ranks.dispatcher); });
}

}  // namespace

std::function<int()> AddCheckCommand(CLI::App* app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app->add_subcommand("check", "CI gate: exit 1 when a threshold fails on any scenario");
  cmd->add_option("config", args->config, "Config file (JSON)")->required();
  cmd->add_option("--gains", args->gains, "Gains file (default: the config's own gains)");
  AddOverridesOption(cmd, &args->overrides);
  cmd->add_option("--max-spread", args->max_spread, "Synchronization spread limit [s]");
  cmd->add_option("--max-iae", args->max_iae, "Summed IAE limit [rad s]");
  cmd->add_option("--max-post-fault-error", args->max_post_fault_error, "Post-fault max |e| limit [rad]");
  cmd->add_option("--max-torque", args->max_torque, "Peak |tau| limit [N m]");
  AddThreadsOption(cmd, &args->threads);
  cmd->add_option("--junit", args->junit, "Write a JUnit XML report: one test case per scenario and threshold");
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunCheck(*args); }) : -1; };
}

}  // namespace tstune::cli
