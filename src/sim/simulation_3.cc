// The simulation engine for planar three-link arms.
#include "sim/simulation_impl.h"

namespace tstune {
template class SimulationT<3>;
}  // namespace tstune
