// ChainArm's description, apart from its dynamics (chain_arm.h says why).
#include "tstune/model/chain_arm.h"

#include <memory>
#include <utility>

namespace tstune {

ChainArm::ChainArm(SerialChain chain, ArmDescription description)
    : ChainArm(std::move(chain), std::make_shared<const ArmDescription>(std::move(description)), Shared{}) {}

ArmDescription ChainArm::Description() const { return *description_; }

}  // namespace tstune
