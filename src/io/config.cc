#include "tstune/io/config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>

#include "io/arm_json.h"
#include "io/gains_json.h"
#include "io/json_reader.h"
#include "io/json_text.h"
#include "io/scenario_json.h"
#include "io/scenario_set.h"
#include "tstune/io/serialization.h"
#include "tstune/io/tuning_config.h"

namespace tstune {
namespace {

RunLimits ParseLimits(JsonReader r) {
  RunLimits limits;
  for (auto [key, value] : {std::pair<const char*, double*>{"steps_per_run", &limits.steps_per_run},
                            {"samples_held", &limits.samples_held},
                            {"steps_per_evaluation", &limits.steps_per_evaluation}}) {
    *value = r.Number(key, *value);
    Require(*value >= 1.0 && *value <= 1e15, r.Field(key), *value, "satisfy 1 <= " + std::string(key) + " <= 1e15");
  }
  r.Finish();
  return limits;
}

CheckThresholds ParseCheckThresholds(const nlohmann::json& check) {
  CheckThresholds t;
  JsonReader r(check, "check");
  for (auto [key, value] :
       {std::pair{"max_spread", &t.max_spread}, std::pair{"max_iae", &t.max_iae},
        std::pair{"max_post_fault_error", &t.max_post_fault_error}, std::pair{"max_torque", &t.max_torque}}) {
    if (!r.Has(key)) {
      r.Get(key);
      continue;
    }
    *value = r.Number(key, 1.0);
    Require(*value > 0.0, r.Field(key), *value, "be > 0");
  }
  r.Finish();
  return t;
}

std::string Count(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

// Work and memory up front: each scenario's steps and samples, and all of them together.
void CheckLimits(const Config& c) {
  double total = 0.0;
  for (size_t k = 0; k < c.scenarios.size(); ++k) {
    const Scenario& s = c.scenarios[k];
    const std::string where = k == 0 && s.name == c.scenario.name ? "scenario" : "scenario_set: scenario " + s.name;
    const double steps = std::round(s.duration / s.dt);
    const double samples = std::round(s.duration * s.sample_rate);
    if (!(steps <= c.limits.steps_per_run)) {
      throw ConfigError(where + ".duration / " + where + ".dt = " + Brief(s.duration) + " s / " + Brief(s.dt) + " s: " +
                        Count(steps) + " RK4 steps, more than limits.steps_per_run = " + Count(c.limits.steps_per_run) +
                        " (raise it in the config's \"limits\" to allow it)");
    }
    if (!(samples <= c.limits.samples_held)) {
      throw ConfigError(where + ".duration = " + Brief(s.duration) + ": " + Count(samples) +
                        " recorded samples, more than limits.samples_held = " + Count(c.limits.samples_held) +
                        " (raise it in the config's \"limits\" to allow it)");
    }
    total += steps;
  }
  if (!(total <= c.limits.steps_per_evaluation)) {
    throw ConfigError("scenario_set: " + std::to_string(c.scenarios.size()) + " scenarios take " + Count(total) +
                      " RK4 steps together, more than limits.steps_per_evaluation = " +
                      Count(c.limits.steps_per_evaluation) + " (raise it in the config's \"limits\" to allow it)");
  }
}

}  // namespace

double LargestInitialError(const std::vector<Scenario>& scenarios) {
  double largest = 0.0;
  for (const Scenario& scenario : scenarios) {
    Eigen::VectorXd reference(scenario.initial_q.size());
    scenario.reference.Evaluate(0.0, reference);
    largest = std::max(largest, (scenario.initial_q - reference).cwiseAbs().maxCoeff());
  }
  return largest;
}

namespace {
void CheckBarrierAboveInitialError(const Gains& gains, const std::vector<Scenario>& scenarios) {
  if (gains.law() != ControlLaw::kNeuralBlf) return;
  const double largest = LargestInitialError(scenarios);
  std::ostringstream rule;
  rule << "satisfy kb > max |e_i(0)| = " << largest << " (the barrier must hold at t = 0)";
  Require(gains["kb"] > largest, "controller.gains.kb", gains["kb"], rule.str());
}
}  // namespace

Config ParseConfig(const nlohmann::json& document, const std::string& base_dir) {
  JsonReader r(document, "");
  Config c;
  c.base_dir = base_dir;
  c.name = r.String("name", "paper");
  Require(IsPlainName(c.name), "name", c.name, "be a plain name: letters, digits, '_', '-', '.'");
  c.arm = ParseArm(r.Object("arm"), base_dir);
  const int dof = c.arm->dof();
  const ArmShape shape = ShapeOf(*c.arm);

  JsonReader controller = r.Object("controller");
  const std::string law_name = controller.String("law", ControlLawToString(ControlLaw::kTimeSynchronized));
  ControlLaw law = ControlLaw::kTimeSynchronized;
  Require(StringToControlLaw(law_name, &law), controller.Field("law"), law_name, "be one of: " + ControlLawNames());
  c.controller.observer = controller.Boolean("observer", true);
  c.controller.gains = ParseGains(controller.Object("gains"), Gains(law));
  controller.Finish();

  Scenario defaults = DefaultScenario(dof);
  defaults.name = c.name;
  c.scenario = ParseScenario(r.Object("scenario"), defaults, shape);

  JsonReader metrics = r.Object("metrics");
  c.metrics.eps_rel = metrics.Number("eps_rel", c.metrics.eps_rel);
  Require(c.metrics.eps_rel > 0.0 && c.metrics.eps_rel < 1.0, metrics.Field("eps_rel"), c.metrics.eps_rel,
          "satisfy 0 < eps_rel < 1");
  c.metrics.eps_abs = metrics.Number("eps_abs", c.metrics.eps_abs);
  Require(c.metrics.eps_abs >= 0.0, metrics.Field("eps_abs"), c.metrics.eps_abs, "be >= 0 [rad]");
  c.metrics.sliding_tolerance = metrics.Number("sliding_tolerance", c.metrics.sliding_tolerance);
  Require(c.metrics.sliding_tolerance > 0.0, metrics.Field("sliding_tolerance"), c.metrics.sliding_tolerance,
          "be > 0 [rad/s]");
  metrics.Finish();
  c.metrics = c.metrics.ForScenario(c.scenario);

  if (const nlohmann::json* set = r.Get("scenario_set")) c.scenario_set = *set;
  c.scenarios = BuildScenarioSet(c.scenario_set, c.scenario, shape);
  CheckBarrierAboveInitialError(c.controller.gains, c.scenarios);
  if (const nlohmann::json* tuning = r.Get("tuning")) c.tuning = *tuning;
  if (const nlohmann::json* check = r.Get("check")) c.check = *check;
  c.limits = ParseLimits(r.Object("limits"));
  c.engine_given = r.Get("engine") != nullptr;
  const std::string engine = r.String("engine", SimulationEngineToString(DefaultSimulationEngine()));
  Require(StringToSimulationEngine(engine, &c.engine), "engine", engine, "be " + SimulationEngineNames());
  if (c.engine == SimulationEngine::kBatched) {
    const std::string unavailable = BatchedEngineUnavailable();
    Require(unavailable.empty(), "engine", engine, "run on this machine: " + unavailable);
  }
  r.Finish();
  // Sections that every command copies into its outputs are validated here, whichever
  // command reads them: a simulate never passes on what it did not check.
  ParseTuningSettings(c);
  c.check_thresholds = ParseCheckThresholds(c.check);
  CheckLimits(c);
  return c;
}

nlohmann::json ConfigToJson(const Config& c) {
  nlohmann::json j;
  j["name"] = c.name;
  j["arm"] = ArmToJson(*c.arm);
  j["controller"] = {{"law", ControlLawToString(c.controller.law())},
                     {"observer", c.controller.observer},
                     {"gains", GainsToJson(c.controller.gains)}};
  j["scenario"] = ScenarioToJson(c.scenario);
  j["metrics"] = {{"eps_rel", c.metrics.eps_rel},
                  {"eps_abs", c.metrics.eps_abs},
                  {"sliding_tolerance", c.metrics.sliding_tolerance}};
  if (!c.scenario_set.is_null()) j["scenario_set"] = c.scenario_set;
  if (!c.tuning.is_null()) j["tuning"] = c.tuning;
  if (!c.check.is_null()) j["check"] = c.check;
  j["limits"] = {{"steps_per_run", c.limits.steps_per_run},
                 {"samples_held", c.limits.samples_held},
                 {"steps_per_evaluation", c.limits.steps_per_evaluation}};
  if (c.engine_given) j["engine"] = SimulationEngineToString(c.engine);
  return j;
}

void ApplyOverride(nlohmann::json* document, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": must have the form dotted.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (!IsValidUtf8(assignment)) throw ConfigError("--set: the assignment is not valid UTF-8");
  nlohmann::json value;
  if (nlohmann::json::accept(text)) {
    value = ParseJsonText(text, "--set " + path);  // valid JSON, checked for depth and duplicate keys
  } else {
    value = text;  // a bare word: a string
  }
  nlohmann::json* node = document;
  std::stringstream parts(path);
  std::string part, walked;
  std::vector<std::string> keys;
  while (std::getline(parts, part, '.')) keys.push_back(part);
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string& key = keys[i];
    if (key.empty()) throw ConfigError("--set " + assignment + ": empty name in the path");
    walked += (walked.empty() ? "" : ".") + key;
    const bool numeric = key.find_first_not_of("0123456789") == std::string::npos;
    if (node->is_array()) {
      const unsigned long index = numeric && key.size() < 10 ? std::stoul(key) : node->size();
      if (index >= node->size()) {
        throw ConfigError("--set " + walked + ": must index the array of " + std::to_string(node->size()) + " entries" +
                          (node->empty() ? "" : " with 0.." + std::to_string(node->size() - 1)));
      }
      node = &(*node)[index];
    } else {
      if (node->is_null() && numeric && i > 0) {
        // An index into something the file leaves to its default: the default is not in
        // the document to index, and an object {"0": ...} would only confuse the parser.
        const std::string parent = walked.substr(0, walked.rfind('.'));
        throw ConfigError("--set " + walked + ": " + parent +
                          " is not in the config (its default applies); set it whole, as --set '" + parent + "=[...]'");
      }
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) {
        throw ConfigError("--set " + walked + ": " + walked.substr(0, walked.rfind('.')) + " is not an object");
      }
      node = &(*node)[key];
    }
  }
  *node = value;
}

void ApplyGainsFile(nlohmann::json* document, const nlohmann::json& gains_file, const std::string& file_name) {
  if (!gains_file.is_object()) throw ConfigError(file_name + ": must be a JSON object");
  if (!document->is_object()) throw ConfigError("config: must be a JSON object");
  nlohmann::json& controller = (*document)["controller"];
  if (controller.is_null()) controller = nlohmann::json::object();
  if (!controller.is_object()) throw ConfigError("controller: must be an object, got " + Brief(controller));
  if (controller.contains("gains") && !controller["gains"].is_object()) {
    throw ConfigError("controller.gains: must be an object, got " + Brief(controller["gains"]));
  }
  std::string law_name = ControlLawToString(ControlLaw::kTimeSynchronized);
  bool changes_law = false;
  if (controller.contains("law") && controller["law"].is_string()) law_name = controller["law"].get<std::string>();
  if (auto it = gains_file.find("controller"); it != gains_file.end()) {
    const ControlLaw law = GainsFileLaw(gains_file, file_name, ControlLaw::kTimeSynchronized);
    // A law whose gains have other names: the file's replace the config's whole, so it must
    // name every one of the law's own (time_synchronized and elementwise share theirs).
    ControlLaw before = ControlLaw::kTimeSynchronized;
    if (StringToControlLaw(law_name, &before) && GainNames(before) != GainNames(law)) {
      controller.erase("gains");
      changes_law = true;
    }
    law_name = it->get<std::string>();
    controller["law"] = *it;
  }
  ControlLaw law = ControlLaw::kTimeSynchronized;
  if (!StringToControlLaw(law_name, &law)) {
    throw ConfigError("controller.law = " + Brief(law_name) + ": must be one of: " + ControlLawNames());
  }
  auto gains = gains_file.find("gains");
  if (gains == gains_file.end()) throw ConfigError(file_name + ": gains: is required");
  // Validate in the file's own terms, so the message points at the file: nothing of another
  // law's, and all of the law's own when the file changes the law.
  ParseGains(JsonReader(*gains, file_name + ": gains"), Gains(law), /*require_own=*/changes_law);
  for (auto it = gains->begin(); it != gains->end(); ++it) controller["gains"][it.key()] = it.value();
}

nlohmann::json ReadConfigDocument(const std::string& path, const std::string& gains_path) {
  nlohmann::json document = LoadJsonFile(path);
  if (!document.is_object()) {
    throw ConfigError(path + ": must hold a JSON object (the config), got " + std::string(document.type_name()));
  }
  if (!gains_path.empty()) ApplyGainsFile(&document, LoadJsonFile(gains_path), gains_path);
  return document;
}

std::string ConfigBaseDir(const std::string& path) { return std::filesystem::path(path).parent_path().string(); }

Config LoadConfig(const std::string& path, const std::string& gains_path, const std::vector<std::string>& overrides,
                  nlohmann::json* resolved_document) {
  return ResolveConfig(ReadConfigDocument(path, gains_path), ConfigBaseDir(path), overrides, resolved_document);
}

Config ResolveConfig(nlohmann::json document, const std::string& base_dir, const std::vector<std::string>& overrides,
                     nlohmann::json* resolved_document) {
  if (!document.is_object()) {
    throw ConfigError("config: must be a JSON object, got " + std::string(document.type_name()));
  }
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  Config config = ParseConfig(document, base_dir);
  if (resolved_document) *resolved_document = ConfigToJson(config);
  return config;
}

}  // namespace tstune
