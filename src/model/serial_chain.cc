#include "tstune/model/serial_chain.h"

namespace tstune {

double SerialChain::TotalMass() const {
  double total = 0.0;
  for (const ChainBody& body : bodies) total += body.mass;
  return total;
}

}  // namespace tstune
