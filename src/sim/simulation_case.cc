#include "tstune/sim/simulation_case.h"

#include "sim/lane_simulation.h"
#include "tstune/sim/simulator.h"

namespace tstune {

std::vector<SimulationCase> MakeCases(const std::shared_ptr<const ArmModel>& arm, const ControllerSettings& controller,
                                      const std::vector<Scenario>& scenarios, const MetricOptions& metrics,
                                      SimulationEngine engine) {
  std::vector<SimulationCase> cases;
  cases.reserve(scenarios.size());
  for (const Scenario& scenario : scenarios)
    cases.push_back({arm, controller, scenario, metrics.ForScenario(scenario), engine});
  return cases;
}

Metrics RunCase(const SimulationCase& simulation_case, const Gains& gains) {
  ControllerSettings settings = simulation_case.controller;
  settings.gains = gains;
  return Evaluate(Simulate(simulation_case.arm, settings, simulation_case.scenario), simulation_case.metrics);
}

std::string LaneCoverageGap(const SimulationCase& simulation_case) {
  if (simulation_case.engine != SimulationEngine::kBatched) return "the scalar engine is chosen";
  return LaneSimulationGap(*simulation_case.arm, simulation_case.controller.law(), simulation_case.scenario);
}

int GroupCapacity(const SimulationCase& simulation_case) {
  return LaneCoverageGap(simulation_case).empty() ? kMaxLanesPerGroup : 1;
}

std::vector<Metrics> RunCaseGroup(const SimulationCase& simulation_case, const std::vector<Gains>& gains) {
  // One run alone is faster on the scalar code than on one lane, with the same bits.
  bool lanes = gains.size() > 1 && LaneCoverageGap(simulation_case).empty();
  for (const Gains& g : gains) lanes = lanes && g.law() == simulation_case.controller.law();
  std::vector<Metrics> out;
  out.reserve(gains.size());
  if (!lanes) {
    for (const Gains& g : gains) out.push_back(RunCase(simulation_case, g));
    return out;
  }
  const auto& arm = static_cast<const TwoLinkArm&>(*simulation_case.arm);  // LaneSimulationGap checked it
  for (const Trajectory& trajectory :
       SimulateLanes(arm, gains, simulation_case.controller.observer, simulation_case.scenario)) {
    out.push_back(Evaluate(trajectory, simulation_case.metrics));
  }
  return out;
}

}  // namespace tstune
