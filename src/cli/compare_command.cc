// tstune compare CONFIG A.json B.json ... [--set P=V]... [--markdown FILE]
// The metrics of several gain sets side by side on the config's scenarios (the mean over
// them when there are several), with relative differences against the first.
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/ranks.h"
#include "cli/report.h"
#include "tstune/io/config.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {
namespace {

struct CompareArgs {
  std::string config, markdown;
  std::vector<std::string> gains, overrides;
  int threads = 0;  // 0: all cores
};

std::string Relative(double value, double reference) {
  if (!std::isfinite(value) || !std::isfinite(reference) || reference == 0.0) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, " (%+.0f%%)", 100.0 * (value - reference) / std::abs(reference));
  return buffer;
}

int Compare(const CompareArgs& args, const std::vector<Config>& configs, const RankContext& ranks);

int RunCompare(const CompareArgs& args) {
  if (args.gains.size() < 1) throw ConfigError("compare: give at least one gains file");
  // Every gain set on the same scenarios: parse them all before simulating anything.
  std::vector<Config> configs;
  auto prepare = [&] {
    std::vector<nlohmann::json> resolved(args.gains.size());
    for (std::size_t g = 0; g < args.gains.size(); ++g) {
      configs.push_back(LoadConfig(args.config, args.gains[g], args.overrides, &resolved[g]));
    }
    if (!args.markdown.empty()) CheckOutputFile(args.markdown);  // before any simulation
    RankWork work{ScenarioCases(configs), ""};
    work.fingerprint = RankFingerprint(resolved, work.cases.size());
    return work;
  };
  return RunOnRanks(args.threads, prepare, [&](const RankContext& ranks) { return Compare(args, configs, ranks); });
}

int Compare(const CompareArgs& args, const std::vector<Config>& configs, const RankContext& ranks) {
  const size_t sets = configs.size(), scenarios = configs.front().scenarios.size();
  const std::vector<std::vector<Metrics>> metrics = RunScenarios(configs, ranks.dispatcher);
  // table[row][set]: the mean over scenarios (a failed run makes its cell inf).
  const auto& rows = Headlines();
  std::vector<std::vector<double>> table(rows.size(), std::vector<double>(sets, 0.0));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t g = 0; g < sets; ++g) {
      for (size_t s = 0; s < scenarios; ++s) {
        const Metrics& m = metrics[g][s];
        const double v = m.status == SimulationStatus::kCompleted ? rows[r].value(m) : INFINITY;
        table[r][g] += v / scenarios;
      }
    }
  }
  std::ostringstream text, md;
  const std::string what = scenarios == 1 ? "scenario " + configs.front().scenarios.front().name
                                          : "mean of " + std::to_string(scenarios) + " scenarios";
  text << "tstune compare: " << configs.front().name << ", " << what << "\n\n";
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "  %-28s", "");
  text << buffer;
  md << "| metric (" << what << ") |";
  for (const std::string& g : args.gains) {
    std::snprintf(buffer, sizeof buffer, " %30s",
                  g.size() > 30 ? ("..." + g.substr(g.size() - 27)).c_str() : g.c_str());
    text << buffer;
    md << " " << g << " |";
  }
  text << "\n";
  md << "\n|---|";
  for (size_t g = 0; g < sets; ++g) md << "---|";
  md << "\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    std::snprintf(buffer, sizeof buffer, "  %-28s", rows[r].label);
    text << buffer;
    md << "| " << MarkdownCell(rows[r].label) << " |";
    for (size_t g = 0; g < sets; ++g) {
      const std::string cell = FormatNumber(table[r][g]) + (g ? Relative(table[r][g], table[r][0]) : "");
      std::snprintf(buffer, sizeof buffer, " %30s", cell.c_str());
      text << buffer;
      md << " " << cell << " |";
    }
    text << "\n";
    md << "\n";
  }
  std::printf("%s", text.str().c_str());
  if (!args.markdown.empty()) {
    WriteFileAtomically(args.markdown, md.str());
    std::printf("\nwrote %s\n", args.markdown.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> AddCompareCommand(CLI::App* app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app->add_subcommand("compare", "Metrics of several gain sets side by side");
  cmd->add_option("config", args->config, "Config file (JSON): the scenarios")->required();
  cmd->add_option("gains", args->gains, "Gains files; differences are against the first")->required();
  AddOverridesOption(cmd, &args->overrides);
  AddEngineOption(cmd, &args->overrides);
  cmd->add_option("--markdown", args->markdown, "Also write the table as Markdown to FILE");
  AddThreadsOption(cmd, &args->threads);
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunCompare(*args); }) : -1; };
}

std::function<int()> AddReportCommand(CLI::App* app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app->add_subcommand("report", "Write report.md and plots of a tuning run");
  cmd->add_option("run_dir", *dir, "A tuning_runs/<name> directory")->required();
  return [cmd, dir]() {
    return cmd->parsed() ? Guarded([&] {
      std::printf("wrote %s\n", WriteReport(*dir).c_str());
      return static_cast<int>(kExitOk);
    })
                         : -1;
  };
}

}  // namespace tstune::cli
