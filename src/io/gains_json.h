// The "gains" object of a config or gains file <-> Gains.
#pragma once

#include <nlohmann/json.hpp>

#include "io/json_reader.h"
#include "tstune/control/gains.h"

namespace tstune {

// Reads every gain reader names over defaults and checks the admissible set (paper
// Theorem 2; docs/equations.md, "Gains and constraints"). Throws ConfigError.
Gains ParseGains(JsonReader reader, const Gains& defaults);

}  // namespace tstune
