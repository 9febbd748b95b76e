// The "scenario" object of a config <-> Scenario (strict: unknown keys are errors, every
// rule checked with the field named). Scenario sets parse their variations with it too.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/json_reader.h"
#include "tstune/sim/scenario.h"

namespace tstune {

// Names become directory names and plot titles: letters, digits, '_', '-', '.' only.
bool IsPlainName(const std::string& name);

// The scenario every omitted key takes its value from: the paper's for two joints, at
// rest with no reference, disturbance or faults otherwise.
Scenario DefaultScenario(int dof);

// What a scenario needs to know of the arm it runs on.
struct ArmShape {
  int dof = 2;
  std::string name;                      // for messages: "the 6-joint arm urdf/ur5.urdf"
  Eigen::VectorXd effort_limit;          // (dof) [N m], +inf where the model gives none ("torque_limit": "urdf")
  std::vector<std::string> joint_names;  // (dof), for messages
  bool takes_payload_offset = false;     // a URDF arm: a payload may sit off the tip frame's origin
  // dof joints, no name, no effort limits (tests, and callers without a model).
  static ArmShape OfJoints(int dof);
};
ArmShape ShapeOf(const ArmModel& arm);

// Reads reader's object over defaults for the arm. Throws ConfigError.
Scenario ParseScenario(JsonReader reader, const Scenario& defaults, const ArmShape& arm);
// Every field written out; ParseScenario(ScenarioToJson(s)) == s.
nlohmann::json ScenarioToJson(const Scenario& scenario);

}  // namespace tstune
