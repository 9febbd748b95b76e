// The simulation engine for the paper's two-joint arm.
#include "sim/simulation_impl.h"

namespace tstune {
template class SimulationT<2>;
}  // namespace tstune
