// The smallest program on tstune's C++ API: load a config, simulate it with its own gains,
// print a few metrics. Usage: simulate_config CONFIG (default configs/paper.json).
#include <cstdio>
#include <exception>

#include "tstune/io/config.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulator.h"

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "configs/paper.json";
  try {
    const tstune::Config config = tstune::LoadConfig(path, /*gains_path=*/"", /*overrides=*/{}, nullptr);
    const tstune::Trajectory run = tstune::Simulate(config.arm, config.controller, config.scenario);
    const tstune::Metrics m = tstune::Evaluate(run, config.metrics.ForScenario(config.scenario));
    std::printf("%s: %s, IAE %.4g rad s, sync spread %.4g s, peak torque %.4g N m\n", config.name.c_str(),
                tstune::SimulationStatusToString(m.status), m.TotalIae(), m.sync_spread, m.torque_peak.maxCoeff());
    return m.status == tstune::SimulationStatus::kCompleted ? 0 : 1;
  } catch (const std::exception& e) {  // a ConfigError names the file, the field and the rule
    std::fprintf(stderr, "simulate_config: %s\n", e.what());
    return 2;
  }
}
