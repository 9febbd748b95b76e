// tstune simulate CONFIG [--gains G.json] [--set PATH=VALUE]... [--out DIR]
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/trajectory_io.h"
#include "tstune/io/config.h"
#include "tstune/io/serialization.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {
namespace {

struct SimulateArgs {
  std::string config;
  std::string gains;
  std::vector<std::string> overrides;
  std::string out;
};

int RunSimulate(const SimulateArgs& args) {
  nlohmann::json resolved;
  const Config config = LoadConfig(args.config, args.gains, args.overrides, &resolved);
  if (!args.out.empty()) {  // before the simulation
    CheckOutputDirectory(args.out);
    if (std::filesystem::is_directory(args.out)) {
      for (const char* file : {"/trajectory.csv", "/metrics.json"}) CheckOutputFile(args.out + file);
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const Trajectory trajectory = Simulate(config.arm, config.controller, config.scenario);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Metrics metrics = Evaluate(trajectory, config.metrics);

  std::cout << "tstune simulate: " << config.name << " (" << SimulationModeToString(config.scenario.mode) << " mode, "
            << ControlLawToString(config.controller.law()) << " law, observer "
            << (config.controller.observer ? "on" : "off") << "), " << config.scenario.duration
            << " s at dt = " << config.scenario.dt << " s in " << FormatNumber(wall, 3) << " s\n\n";
  if (config.scenarios.size() > 1) {
    std::cout << "  (the config's scenario_set has " << config.scenarios.size()
              << " scenarios: simulate runs the base scenario; check and compare run them all)\n\n";
  }
  std::cout << FormatMetricsTable(metrics, config.controller.gains, JointNames(*config.arm));

  if (!args.out.empty()) {
    nlohmann::json out = MetricsToJson(metrics);
    out.update(GainFactsToJson(config.controller.gains, config.scenario.initial_observer_error.norm()));
    out.update(RunMetadata(resolved));
    out["wall_time"] = wall;
    CreateDirectories(args.out);
    // Streamed: a long run's CSV is never held as one string.
    AtomicFileWriter csv(args.out + "/trajectory.csv");
    WriteTrajectoryCsv(trajectory, JointNames(*config.arm), [&](const std::string& piece) { csv.Write(piece); });
    csv.Commit();
    WriteFileAtomically(args.out + "/metrics.json", out.dump(2) + "\n");
    std::cout << "\nwrote " << args.out << "/metrics.json and " << args.out << "/trajectory.csv\n";
  }
  return kExitOk;
}

}  // namespace

std::function<int()> AddSimulateCommand(CLI::App* app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app->add_subcommand("simulate", "One closed-loop run and its metrics");
  cmd->add_option("config", args->config, "Config file (JSON)")->required();
  cmd->add_option("--gains", args->gains, "Gains file {\"controller\": law, \"gains\": {...}}");
  AddOverridesOption(cmd, &args->overrides);
  cmd->add_option("--out", args->out, "Write DIR/metrics.json and DIR/trajectory.csv");
  return [cmd, args]() { return cmd->parsed() ? Guarded([&] { return RunSimulate(*args); }) : -1; };
}

}  // namespace tstune::cli
