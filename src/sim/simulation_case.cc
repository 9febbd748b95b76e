#include "tstune/sim/simulation_case.h"

#include "tstune/sim/simulator.h"

namespace tstune {

std::vector<SimulationCase> MakeCases(const std::shared_ptr<const ArmModel>& arm, const ControllerSettings& controller,
                                      const std::vector<Scenario>& scenarios, const MetricOptions& metrics) {
  std::vector<SimulationCase> cases;
  cases.reserve(scenarios.size());
  for (const Scenario& scenario : scenarios)
    cases.push_back({arm, controller, scenario, metrics.ForScenario(scenario)});
  return cases;
}

Metrics RunCase(const SimulationCase& simulation_case, const Gains& gains) {
  ControllerSettings settings = simulation_case.controller;
  settings.gains = gains;
  return Evaluate(Simulate(simulation_case.arm, settings, simulation_case.scenario), simulation_case.metrics);
}

}  // namespace tstune
