// A run's configuration: the strict JSON schema of configs/*.json <-> structs.
// Everything omitted takes the paper's value (docs/equations.md); unknown keys are errors.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tstune/control/controller.h"
#include "tstune/errors.h"
#include "tstune/model/arm_model.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/simulation_engine.h"

namespace tstune {

// Upper bounds on the work and memory a config may ask for, refused up front with the
// limit's name (raise it in the config's "limits" object when you mean it).
struct RunLimits {
  double steps_per_run = 2e8;         // RK4 steps of one scenario (about 100 s on one core)
  double samples_held = 2e6;          // recorded samples of one run (about 300 MB for two joints)
  double steps_per_evaluation = 1e9;  // RK4 steps of all scenarios together: one cost evaluation, one check
};

// The config's "check" object: the default thresholds of tstune check, each > 0; NaN: none.
struct CheckThresholds {
  double max_spread = std::numeric_limits<double>::quiet_NaN();            // [s]
  double max_iae = std::numeric_limits<double>::quiet_NaN();               // [rad s]
  double max_post_fault_error = std::numeric_limits<double>::quiet_NaN();  // [rad]
  double max_torque = std::numeric_limits<double>::quiet_NaN();            // [N m]
};

struct Config {
  std::string name = "paper";
  std::string base_dir;                 // where relative paths in it are read from (the file's directory)
  std::shared_ptr<const ArmModel> arm;  // the controller's nominal model
  ControllerSettings controller;
  Scenario scenario;                 // the base scenario ("scenario")
  std::vector<Scenario> scenarios;   // what costs and checks run over ("scenario_set"; default: the base)
  MetricOptions metrics;             // tolerances; ForScenario() adds each scenario's times
  nlohmann::json scenario_set;       // the "scenario_set" object as written (null: none)
  nlohmann::json tuning;             // the "tuning" object as written, parsed by tuning_config.h
  nlohmann::json check;              // the "check" object as written
  CheckThresholds check_thresholds;  // and as read
  RunLimits limits;                  // "limits"
  // "engine": which code simulates (tstune/sim/simulation_engine.h; both give the same
  // bits); DefaultSimulationEngine() when not given, and written back only when given, so
  // that configs without it resolve as before.
  SimulationEngine engine = SimulationEngine::kScalar;
  bool engine_given = false;
};

// Parses and validates a whole config document; relative file names in it (arm.urdf) are
// read from base_dir ("": the working directory). Throws ConfigError.
Config ParseConfig(const nlohmann::json& document, const std::string& base_dir = "");
// The fully resolved config, every default written out; ParseConfig(ConfigToJson(c)) == c.
nlohmann::json ConfigToJson(const Config& config);

// Applies "dotted.path=value" to the document (value parsed as JSON, else taken as a
// string), creating objects along the way. Throws ConfigError for a malformed assignment.
void ApplyOverride(nlohmann::json* document, const std::string& assignment);

// Applies a gains file {"controller": "<law>", "gains": {...}, ...}: the law and every
// gain it names replace the document's. Throws ConfigError naming the file's field.
void ApplyGainsFile(nlohmann::json* document, const nlohmann::json& gains_file, const std::string& file_name);

// The largest |q_i(0) - q_d,i(0)| over the scenarios [rad]: the neural_blf law's kb
// must exceed it (the barrier holds at t = 0), and the tuner's box for kb starts above it.
double LargestInitialError(const std::vector<Scenario>& scenarios);

// The file a URDF arm object reads (base_dir joined with its "urdf"), or "" for other
// models: what a run directory copies.
std::string UrdfPathOf(const nlohmann::json& arm, const std::string& base_dir);

// A config document in memory (the Python module's Config.from_dict): applies the
// overrides in order and parses it; relative file names in it are read from base_dir. What
// LoadConfig does once the file is read. Throws ConfigError.
Config ResolveConfig(nlohmann::json document, const std::string& base_dir, const std::vector<std::string>& overrides,
                     nlohmann::json* resolved_document);

// A config file's document with the gains file (if any) applied, not yet parsed; and the
// directory its relative paths are read from.
nlohmann::json ReadConfigDocument(const std::string& path, const std::string& gains_path);
std::string ConfigBaseDir(const std::string& path);

// Reads a config file, applies the gains file (if any) and the overrides in order, and
// parses the result: ResolveConfig(ReadConfigDocument(path, gains_path), ConfigBaseDir(path), ...).
Config LoadConfig(const std::string& path, const std::string& gains_path, const std::vector<std::string>& overrides,
                  nlohmann::json* resolved_document);

}  // namespace tstune
