// The scenarios a cost is taken over: the config's base scenario alone, an explicit list
// of variations, or a seeded generator of variations (initial state box, plant payload
// and inertia scale, fault onset and severity, sensor noise).
//
//   "scenario_set": {"list": [{"name": "heavy", "plant": {"payload_mass": 0.4}}, ...]}
//   "scenario_set": {"generate": {"count": 16, "seed": 7,
//                     "initial_q": {"min": [0.8, -0.2], "max": [1.2, 0.2]},
//                     "payload_mass": {"min": 0.0, "max": 0.5},
//                     "inertia_scale": {"min": 0.9, "max": 1.1},
//                     "fault_onset_shift": {"min": -2.0, "max": 2.0},
//                     "fault_severity_scale": {"min": 0.8, "max": 1.2},
//                     "sensor_noise": {"position_std": 1e-5, "velocity_std": 1e-4}}}
// Each variation is a JSON patch merged onto the resolved base scenario, then validated
// as a scenario: whatever the file can say, a variation can say.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "io/scenario_json.h"
#include "tstune/sim/scenario.h"

namespace tstune {

// Throws ConfigError naming the field. set_document may be null (the base alone).
std::vector<Scenario> BuildScenarioSet(const nlohmann::json& set_document, const Scenario& base, const ArmShape& arm);

}  // namespace tstune
