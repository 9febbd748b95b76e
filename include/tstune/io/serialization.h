// The domain's values as JSON, in one place: the model, control and sim layers know no
// file format. What a config, a gains file, metrics.json and summary.json hold.
#pragma once

#include <nlohmann/json.hpp>

#include "tstune/control/gains.h"
#include "tstune/model/arm_model.h"
#include "tstune/sim/metrics.h"

namespace tstune {

// A number as JSON, null when it is not finite (JSON has no infinity or NaN; the status
// fields beside it say which it was).
nlohmann::json FiniteOrNull(double value);

// The config's "arm" object of a model: {"model": ..., and its parameters}.
nlohmann::json ArmToJson(const ArmModel& arm);

// {"zeta1": ..., ...}: every gain by name (the form of a gains file's "gains").
nlohmann::json GainsToJson(const Gains& gains);

// metrics.json's body: numbers, with null for infinity and NaN (the *_status keys say which).
nlohmann::json MetricsToJson(const Metrics& metrics);

}  // namespace tstune
