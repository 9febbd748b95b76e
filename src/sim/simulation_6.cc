// The simulation engine for six-joint manipulators (UR5).
#include "sim/simulation_impl.h"

namespace tstune {
template class SimulationT<6>;
}  // namespace tstune
