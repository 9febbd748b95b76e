#include "tstune/control/controller.h"

namespace tstune {

const char* ControlLawToString(ControlLaw law) {
  return law == ControlLaw::kTimeSynchronized ? "time_synchronized" : "elementwise";
}

bool StringToControlLaw(const std::string& name, ControlLaw* law) {
  if (name == "time_synchronized") {
    *law = ControlLaw::kTimeSynchronized;
    return true;
  }
  if (name == "elementwise") {
    *law = ControlLaw::kElementwise;
    return true;
  }
  return false;
}

SlidingModeController::SlidingModeController(const ControllerSettings& settings)
    : settings_(settings), k_(ComputeSwitchingCoefficients(settings.gains)) {}

}  // namespace tstune
