#include "tstune/control/controller.h"

#include "tstune/enum_names.h"

namespace tstune {

namespace {
constexpr EnumName<ControlLaw> kLawNames[] = {{ControlLaw::kTimeSynchronized, "time_synchronized"},
                                              {ControlLaw::kElementwise, "elementwise"}};
}  // namespace

const char* ControlLawToString(ControlLaw law) { return NameOf(kLawNames, law); }

bool StringToControlLaw(const std::string& name, ControlLaw* law) { return ValueInto(kLawNames, name, law); }

SlidingModeController::SlidingModeController(const ControllerSettings& settings)
    : settings_(settings), k_(ComputeSwitchingCoefficients(settings.gains)) {}

}  // namespace tstune
