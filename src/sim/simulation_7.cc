// The simulation engine for seven-joint manipulators (Panda).
#include "sim/simulation_impl.h"

namespace tstune {
template class SimulationT<7>;
}  // namespace tstune
