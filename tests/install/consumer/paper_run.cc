// The paper's ideal-mode run through an installed tstune's public headers: prints the
// total IAE and the synchronization spread, exits 1 unless the run completes and the
// joints arrive together (docs/equations.md, "Metrics").
#include <cstdio>
#include <memory>

#include "tstune/model/two_link_arm.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulator.h"

int main() {
  const auto arm = std::make_shared<tstune::TwoLinkArm>(tstune::TwoLinkParameters::Paper());
  const tstune::ControllerSettings controller;  // the paper's gains
  const tstune::Scenario scenario = tstune::Scenario::Paper();
  const tstune::Metrics m =
      tstune::Evaluate(tstune::Simulate(arm, controller, scenario), tstune::MetricOptions().ForScenario(scenario));
  std::printf("iae_total %.6g sync_spread %.6g\n", m.TotalIae(), m.sync_spread);
  return m.status == tstune::SimulationStatus::kCompleted && m.sync_spread < 0.05 ? 0 : 1;
}
