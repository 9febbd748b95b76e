#include "tstune/sim/simulator.h"

#include "sim/check.h"
#include "sim/simulation.h"

namespace tstune {

// Instantiated in simulation_<N>.cc, one translation unit each (see simulation_impl.h).
extern template class SimulationT<2>;
extern template class SimulationT<3>;
extern template class SimulationT<6>;
extern template class SimulationT<7>;
extern template class SimulationT<Eigen::Dynamic>;

namespace {
template <int N>
Trajectory RunToEnd(std::shared_ptr<const ArmModel> nominal, const ControllerSettings& controller,
                    const Scenario& scenario) {
  SimulationT<N> simulation(std::move(nominal), controller, scenario);
  simulation.Advance(scenario.TotalSteps());
  return simulation.TakeTrajectory();
}
}  // namespace

Trajectory Simulate(std::shared_ptr<const ArmModel> nominal, const ControllerSettings& controller,
                    const Scenario& scenario) {
  TSTUNE_CHECK(nominal != nullptr);
  switch (nominal->dof()) {
    case 2: return RunToEnd<2>(std::move(nominal), controller, scenario);
    case 3: return RunToEnd<3>(std::move(nominal), controller, scenario);
    case 6: return RunToEnd<6>(std::move(nominal), controller, scenario);
    case 7: return RunToEnd<7>(std::move(nominal), controller, scenario);
    default: return RunToEnd<Eigen::Dynamic>(std::move(nominal), controller, scenario);
  }
}

}  // namespace tstune
