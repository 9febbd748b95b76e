// A simulation case: an arm, a controller, a scenario and how its metrics are taken;
// run with any gains, it gives the same Metrics bit for bit in every process of the same
// build (the unit of work the job dispatchers spread over threads and MPI ranks).
#pragma once

#include <memory>
#include <vector>

#include "tstune/control/controller.h"
#include "tstune/model/arm_model.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/scenario.h"

namespace tstune {

struct SimulationCase {
  std::shared_ptr<const ArmModel> arm;
  ControllerSettings controller;  // its gains are replaced by a job's
  Scenario scenario;
  MetricOptions metrics;  // already ForScenario(scenario)
};

// One case per scenario, all with the same arm and controller.
std::vector<SimulationCase> MakeCases(const std::shared_ptr<const ArmModel>& arm, const ControllerSettings& controller,
                                      const std::vector<Scenario>& scenarios, const MetricOptions& metrics);

// Simulates the case with these gains and takes its metrics.
Metrics RunCase(const SimulationCase& simulation_case, const Gains& gains);

}  // namespace tstune
