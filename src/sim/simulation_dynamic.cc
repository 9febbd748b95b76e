// The simulation engine for every other joint count.
#include "sim/simulation_impl.h"

namespace tstune {
template class SimulationT<Eigen::Dynamic>;
}  // namespace tstune
