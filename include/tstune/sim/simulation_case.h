// A simulation case: an arm, a controller, a scenario, how its metrics are taken and the
// engine that runs it; run with any gains, it gives the same Metrics bit for bit in every
// process of the same build on CPUs of one arithmetic class, on either engine (the unit
// of work the job dispatchers spread over threads and MPI ranks).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tstune/control/controller.h"
#include "tstune/model/arm_model.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/simulation_engine.h"

namespace tstune {

struct SimulationCase {
  std::shared_ptr<const ArmModel> arm;
  ControllerSettings controller;  // its gains are replaced by a job's
  Scenario scenario;
  MetricOptions metrics;  // already ForScenario(scenario)
  SimulationEngine engine = SimulationEngine::kScalar;
};

// One case per scenario, all with the same arm, controller and engine.
std::vector<SimulationCase> MakeCases(const std::shared_ptr<const ArmModel>& arm, const ControllerSettings& controller,
                                      const std::vector<Scenario>& scenarios, const MetricOptions& metrics,
                                      SimulationEngine engine = SimulationEngine::kScalar);

// Simulates the case with these gains and takes its metrics: on the scalar code, whichever
// the engine (one run alone is faster there than on one lane, and has the same bits).
Metrics RunCase(const SimulationCase& simulation_case, const Gains& gains);

// The most gain sets of one case that RunCaseGroup runs in lock-step, one per SIMD lane.
// Past 16 a group gains little and holds a trajectory per lane (docs/performance.md,
// "the batched engine in the tuner").
constexpr int kMaxLanesPerGroup = 16;

// Why the batched engine runs this case on the scalar code ("" when it runs it on lanes):
// the arm, the law or the mode it does not cover yet, or the scalar engine chosen.
std::string LaneCoverageGap(const SimulationCase& simulation_case);

// How many jobs of the case one RunCaseGroup call should hold: kMaxLanesPerGroup when its
// engine runs it on lanes, else 1 (a group gains nothing on the scalar code).
int GroupCapacity(const SimulationCase& simulation_case);

// RunCase of the case with each of these gains, in order: on lanes when the case runs on
// them, there are two or more and every gain set is of the case's law, else one by one.
// Each result is the same bit for bit whatever else the group holds, and in whichever
// position.
std::vector<Metrics> RunCaseGroup(const SimulationCase& simulation_case, const std::vector<Gains>& gains);

}  // namespace tstune
