#include "tstune/config.h"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "tstune/scenario_set.h"
#include "tstune/two_link_arm.h"

namespace tstune {
namespace {

// Names become directory names and plot titles: nothing a shell or gnuplot would read.
bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 100 || name == "." || name == "..") return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

nlohmann::json ToJsonArray(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

std::shared_ptr<const ArmModel> ParseArm(JsonReader r) {
  const std::string model = r.String("model", "two_link");
  Require(model == "two_link", r.Field("model"), model, "be one of: two_link");
  TwoLinkParameters p = TwoLinkParameters::Paper();
  auto pair = [&](const char* key, std::array<double, 2>* out, bool positive) {
    if (!r.Has(key)) {
      r.Get(key);
      return false;
    }
    const Eigen::VectorXd v = r.Vector(key, Eigen::VectorXd(), 2);
    for (int i = 0; i < 2; ++i) {
      Require(positive ? v[i] > 0.0 : v[i] >= 0.0, r.Field(key) + "." + std::to_string(i), v[i],
              positive ? "be > 0" : "be >= 0");
      (*out)[i] = v[i];
    }
    return true;
  };
  pair("link_mass", &p.link_mass, true);
  pair("link_length", &p.link_length, true);
  if (!pair("com_distance", &p.com_distance, true)) {
    for (int i = 0; i < 2; ++i) p.com_distance[i] = TwoLinkParameters::DefaultComDistance(p.link_length[i]);
  }
  if (!pair("link_inertia", &p.link_inertia, false)) {
    for (int i = 0; i < 2; ++i) {
      p.link_inertia[i] = TwoLinkParameters::DefaultInertia(p.link_mass[i], p.link_length[i]);
    }
  }
  for (int i = 0; i < 2; ++i) {
    Require(p.com_distance[i] <= p.link_length[i], r.Field("com_distance") + "." + std::to_string(i),
            p.com_distance[i], "not exceed the link length " + Brief(p.link_length[i]));
  }
  p.gravity = r.Number("gravity", p.gravity);
  Require(p.gravity >= 0.0, r.Field("gravity"), p.gravity, "be >= 0");
  r.Finish();
  return std::make_shared<TwoLinkArm>(p);
}

Waveform ParseWaveform(JsonReader r, const Waveform& defaults, int dof) {
  Waveform w(dof);
  if (r.Has("offset") || r.Has("terms")) {
    w.offset() = r.Vector("offset", Eigen::VectorXd::Zero(dof), dof);
  } else {
    r.Get("offset");
    w = defaults;
  }
  for (JsonReader t : r.ObjectArray("terms")) {
    SinusoidTerm term;
    const long joint = t.Integer("joint", 0);
    Require(joint >= 1 && joint <= dof, t.Field("joint"), joint,
            "be a joint number from 1 to " + std::to_string(dof));
    term.channel = static_cast<int>(joint - 1);
    const std::string shape = t.String("function", "sin");
    Require(StringToWaveShape(shape, &term.shape), t.Field("function"), shape, "be one of: sin, cos");
    term.amplitude = t.Number("amplitude", 0.0);
    term.omega = t.Number("omega", 0.0);
    term.chirp = t.Number("chirp", 0.0);
    term.phase = t.Number("phase", 0.0);
    t.Finish();
    w.terms().push_back(term);
  }
  r.Finish();
  return w;
}

nlohmann::json WaveformToJson(const Waveform& w) {
  nlohmann::json terms = nlohmann::json::array();
  for (const SinusoidTerm& t : w.terms()) {
    terms.push_back({{"joint", t.channel + 1},
                     {"function", WaveShapeToString(t.shape)},
                     {"amplitude", t.amplitude},
                     {"omega", t.omega},
                     {"chirp", t.chirp},
                     {"phase", t.phase}});
  }
  return {{"offset", ToJsonArray(w.offset())}, {"terms", terms}};
}

Friction ParseFriction(JsonReader r, const Friction& d, int dof) {
  Friction f;
  f.viscous = r.Vector("viscous", d.viscous, dof);
  f.coulomb = r.Vector("coulomb", d.coulomb, dof);
  f.smoothing_velocity = r.Vector("smoothing_velocity", d.smoothing_velocity, dof);
  for (int i = 0; i < dof; ++i) {
    const std::string k = "." + std::to_string(i);
    Require(f.viscous[i] >= 0.0, r.Field("viscous") + k, f.viscous[i], "be >= 0");
    Require(f.coulomb[i] >= 0.0, r.Field("coulomb") + k, f.coulomb[i], "be >= 0");
    Require(f.smoothing_velocity[i] > 0.0, r.Field("smoothing_velocity") + k,
            f.smoothing_velocity[i], "be > 0");
  }
  r.Finish();
  return f;
}

ActuatorFaults ParseFaults(JsonReader* parent, const ActuatorFaults& defaults, int dof) {
  if (!parent->Has("faults")) {
    parent->Get("faults");
    return defaults;
  }
  std::vector<ActuatorFault> faults;
  std::set<int> joints;
  for (JsonReader r : parent->ObjectArray("faults")) {
    ActuatorFault f;
    const long joint = r.Integer("joint", 0);
    Require(joint >= 1 && joint <= dof, r.Field("joint"), joint,
            "be a joint number from 1 to " + std::to_string(dof));
    Require(joints.insert(static_cast<int>(joint)).second, r.Field("joint"), joint,
            "not repeat the joint of another fault");
    f.joint = static_cast<int>(joint - 1);
    f.onset = r.RequiredNumber("onset");
    Require(f.onset >= 0.0, r.Field("onset"), f.onset, "be >= 0");
    f.effectiveness = r.Number("effectiveness", 1.0);
    Require(f.effectiveness >= 0.0 && f.effectiveness <= 1.0, r.Field("effectiveness"),
            f.effectiveness, "satisfy 0 <= effectiveness <= 1");
    f.bias = r.Number("bias", 0.0);
    const nlohmann::json* rate = r.Get("rate");
    if (rate && !(rate->is_string() && rate->get<std::string>() == "abrupt")) {
      Require(rate->is_number(), r.Field("rate"), *rate, "be \"abrupt\" or a number > 0 [1/s]");
      f.rate = AsNumber(*rate, r.Field("rate"));
      Require(f.rate > 0.0, r.Field("rate"), *rate, "be \"abrupt\" or a number > 0 [1/s]");
    }
    r.Finish();
    faults.push_back(f);
  }
  return ActuatorFaults(faults);
}

nlohmann::json FaultsToJson(const ActuatorFaults& faults) {
  nlohmann::json a = nlohmann::json::array();
  for (const ActuatorFault& f : faults.faults()) {
    a.push_back({{"joint", f.joint + 1},
                 {"onset", f.onset},
                 {"effectiveness", f.effectiveness},
                 {"bias", f.bias},
                 {"rate", std::isinf(f.rate) ? nlohmann::json("abrupt") : nlohmann::json(f.rate)}});
  }
  return a;
}

Scenario DefaultScenario(int dof) {
  if (dof == 2) return Scenario::Paper();
  Scenario s;
  s.reference = Waveform(dof);
  s.disturbance = Waveform(dof);
  s.friction = Friction::Default(dof);
  s.initial_q = s.initial_qd = s.initial_observer_error = Eigen::VectorXd::Zero(dof);
  return s;
}

}  // namespace

Gains ParseGains(JsonReader r, const Gains& defaults) {
  Gains g = defaults;
  for (const char* name : GainNames()) *GainByName(&g, name) = r.Number(name, *GainByName(&g, name));
  r.Finish();
  for (const char* name : GainNames()) {
    std::string rule;
    const double v = *GainByName(&g, name);
    const bool admissible = GainSatisfiesRule(name, v, &rule);  // fills rule: call before Require
    Require(admissible, r.Field(name), v, "satisfy " + rule);
  }
  return g;
}

nlohmann::json GainsToJson(const Gains& g) {
  nlohmann::json j = nlohmann::json::object();
  for (const char* name : GainNames()) j[name] = GainByName(g, name);
  return j;
}

Scenario ParseScenario(JsonReader r, const Scenario& d, int dof) {
  Scenario s = d;
  s.name = r.String("name", d.name);
  Require(IsPlainName(s.name), r.Field("name"), s.name, "be a plain name: letters, digits, '_', '-', '.'");
  s.duration = r.Number("duration", d.duration);
  Require(s.duration > 0.0, r.Field("duration"), s.duration, "be > 0 [s]");
  s.dt = r.Number("dt", d.dt);
  Require(s.dt > 0.0, r.Field("dt"), s.dt, "be > 0 [s]");
  const std::string mode = r.String("mode", SimulationModeToString(d.mode));
  Require(StringToSimulationMode(mode, &s.mode), r.Field("mode"), mode, "be one of: ideal, sampled");
  s.sample_rate = r.Number("sample_rate", d.sample_rate);
  Require(s.sample_rate > 0.0, r.Field("sample_rate"), s.sample_rate, "be > 0 [Hz]");
  const double ts = s.sample_period();
  const double steps = std::round(ts / s.dt);
  Require(steps >= 1.0 && std::abs(steps * s.dt - ts) <= 1e-9 * ts, r.Field("dt"), s.dt,
          "divide the sample period " + Brief(ts) + " s (1 / scenario.sample_rate)");
  const double samples = std::round(s.duration / ts);
  Require(samples >= 1.0 && std::abs(samples * ts - s.duration) <= 1e-9 * s.duration, r.Field("duration"),
          s.duration, "be a whole number of sample periods " + Brief(ts) + " s");
  // Memory: the trajectory keeps 9 n-vectors per sample.
  Require(samples <= 5e6 && s.duration / s.dt <= 2e9, r.Field("duration"), s.duration,
          "need at most 5e6 samples and 2e9 steps");

  JsonReader init = r.Object("initial_state");
  s.initial_q = init.Vector("q", d.initial_q, dof);
  s.initial_qd = init.Vector("qd", d.initial_qd, dof);
  s.initial_observer_error = init.Vector("observer_error", d.initial_observer_error, dof);
  init.Finish();

  s.reference = ParseWaveform(r.Object("reference"), d.reference, dof);
  s.disturbance = ParseWaveform(r.Object("disturbance"), d.disturbance, dof);
  s.friction = ParseFriction(r.Object("friction"), d.friction, dof);
  s.faults = ParseFaults(&r, d.faults, dof);

  JsonReader plant = r.Object("plant");
  s.plant.payload_mass = plant.Number("payload_mass", d.plant.payload_mass);
  Require(s.plant.payload_mass >= 0.0, plant.Field("payload_mass"), s.plant.payload_mass, "be >= 0 [kg]");
  s.plant.inertia_scale = plant.Number("inertia_scale", d.plant.inertia_scale);
  Require(s.plant.inertia_scale > 0.0, plant.Field("inertia_scale"), s.plant.inertia_scale, "be > 0");
  plant.Finish();

  JsonReader noise = r.Object("sensor_noise");
  s.noise.seed = static_cast<std::uint64_t>(noise.Integer("seed", static_cast<long>(d.noise.seed)));
  s.noise.position_std = noise.Number("position_std", d.noise.position_std);
  Require(s.noise.position_std >= 0.0, noise.Field("position_std"), s.noise.position_std, "be >= 0 [rad]");
  s.noise.velocity_std = noise.Number("velocity_std", d.noise.velocity_std);
  Require(s.noise.velocity_std >= 0.0, noise.Field("velocity_std"), s.noise.velocity_std, "be >= 0 [rad/s]");
  noise.Finish();
  Require(!s.noise.enabled() || s.mode == SimulationMode::kSampled, noise.Field("position_std"),
          s.noise.position_std, "be 0 unless scenario.mode = sampled (noise is a measurement effect)");

  if (const nlohmann::json* limit = r.Get("torque_limit"); limit && !limit->is_null()) {
    s.torque_limit = limit->is_number() ? Eigen::VectorXd::Constant(dof, AsNumber(*limit, r.Field("torque_limit")))
                                        : AsVector(*limit, r.Field("torque_limit"), dof);
    for (int i = 0; i < dof; ++i) {
      Require(s.torque_limit[i] > 0.0, r.Field("torque_limit") + "." + std::to_string(i),
              s.torque_limit[i], "be > 0 [N m] (null: no limit)");
    }
  } else if (limit) {
    s.torque_limit.resize(0);
  }
  s.state_bound = r.Number("state_bound", d.state_bound);
  Require(s.state_bound > 0.0, r.Field("state_bound"), s.state_bound, "be > 0");
  r.Finish();
  return s;
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["duration"] = s.duration;
  j["dt"] = s.dt;
  j["mode"] = SimulationModeToString(s.mode);
  j["sample_rate"] = s.sample_rate;
  j["initial_state"] = {{"q", ToJsonArray(s.initial_q)},
                        {"qd", ToJsonArray(s.initial_qd)},
                        {"observer_error", ToJsonArray(s.initial_observer_error)}};
  j["reference"] = WaveformToJson(s.reference);
  j["disturbance"] = WaveformToJson(s.disturbance);
  j["friction"] = {{"viscous", ToJsonArray(s.friction.viscous)},
                   {"coulomb", ToJsonArray(s.friction.coulomb)},
                   {"smoothing_velocity", ToJsonArray(s.friction.smoothing_velocity)}};
  j["faults"] = FaultsToJson(s.faults);
  j["plant"] = {{"payload_mass", s.plant.payload_mass}, {"inertia_scale", s.plant.inertia_scale}};
  j["sensor_noise"] = {{"seed", s.noise.seed},
                       {"position_std", s.noise.position_std},
                       {"velocity_std", s.noise.velocity_std}};
  j["torque_limit"] = s.torque_limit.size() ? ToJsonArray(s.torque_limit) : nlohmann::json();
  j["state_bound"] = s.state_bound;
  return j;
}

Config ParseConfig(const nlohmann::json& document) {
  JsonReader r(document, "");
  Config c;
  c.name = r.String("name", "paper");
  Require(IsPlainName(c.name), "name", c.name, "be a plain name: letters, digits, '_', '-', '.'");
  c.arm = ParseArm(r.Object("arm"));
  const int dof = c.arm->dof();

  JsonReader controller = r.Object("controller");
  const std::string law = controller.String("law", ControlLawToString(c.controller.law));
  Require(StringToControlLaw(law, &c.controller.law), controller.Field("law"), law,
          "be one of: time_synchronized, elementwise");
  c.controller.observer = controller.Boolean("observer", true);
  c.controller.gains = ParseGains(controller.Object("gains"), Gains{});
  controller.Finish();

  Scenario defaults = DefaultScenario(dof);
  defaults.name = c.name;
  c.scenario = ParseScenario(r.Object("scenario"), defaults, dof);

  JsonReader metrics = r.Object("metrics");
  c.metrics.eps_rel = metrics.Number("eps_rel", c.metrics.eps_rel);
  Require(c.metrics.eps_rel > 0.0 && c.metrics.eps_rel < 1.0, metrics.Field("eps_rel"),
          c.metrics.eps_rel, "satisfy 0 < eps_rel < 1");
  c.metrics.eps_abs = metrics.Number("eps_abs", c.metrics.eps_abs);
  Require(c.metrics.eps_abs >= 0.0, metrics.Field("eps_abs"), c.metrics.eps_abs, "be >= 0 [rad]");
  c.metrics.sliding_tolerance = metrics.Number("sliding_tolerance", c.metrics.sliding_tolerance);
  Require(c.metrics.sliding_tolerance > 0.0, metrics.Field("sliding_tolerance"),
          c.metrics.sliding_tolerance, "be > 0 [rad/s]");
  metrics.Finish();
  c.metrics = c.metrics.ForScenario(c.scenario);

  if (const nlohmann::json* set = r.Get("scenario_set")) c.scenario_set = *set;
  c.scenarios = BuildScenarioSet(c.scenario_set, c.scenario, dof);
  if (const nlohmann::json* tuning = r.Get("tuning")) c.tuning = *tuning;
  if (const nlohmann::json* check = r.Get("check")) c.check = *check;
  r.Finish();
  return c;
}

nlohmann::json ConfigToJson(const Config& c) {
  nlohmann::json j;
  j["name"] = c.name;
  j["arm"] = c.arm->ToJson();
  j["controller"] = {{"law", ControlLawToString(c.controller.law)},
                     {"observer", c.controller.observer},
                     {"gains", GainsToJson(c.controller.gains)}};
  j["scenario"] = ScenarioToJson(c.scenario);
  j["metrics"] = {{"eps_rel", c.metrics.eps_rel},
                  {"eps_abs", c.metrics.eps_abs},
                  {"sliding_tolerance", c.metrics.sliding_tolerance}};
  if (!c.scenario_set.is_null()) j["scenario_set"] = c.scenario_set;
  if (!c.tuning.is_null()) j["tuning"] = c.tuning;
  if (!c.check.is_null()) j["check"] = c.check;
  return j;
}

void ApplyOverride(nlohmann::json* document, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": must have the form dotted.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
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
        throw ConfigError("--set " + walked + ": must index the array of " + std::to_string(node->size()) +
                          " entries" + (node->empty() ? "" : " with 0.." + std::to_string(node->size() - 1)));
      }
      node = &(*node)[index];
    } else {
      if (node->is_null() && numeric && i > 0) {
        // An index into something the file leaves to its default: the default is not in
        // the document to index, and an object {"0": ...} would only confuse the parser.
        const std::string parent = walked.substr(0, walked.rfind('.'));
        throw ConfigError("--set " + walked + ": " + parent +
                          " is not in the config (its default applies); set it whole, as --set '" + parent +
                          "=[...]'");
      }
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) {
        throw ConfigError("--set " + walked + ": " + walked.substr(0, walked.rfind('.')) +
                          " is not an object");
      }
      node = &(*node)[key];
    }
  }
  *node = value;
}

void ApplyGainsFile(nlohmann::json* document, const nlohmann::json& gains_file,
                    const std::string& file_name) {
  if (!gains_file.is_object()) throw ConfigError(file_name + ": must be a JSON object");
  if (!document->is_object()) throw ConfigError("config: must be a JSON object");
  nlohmann::json& controller = (*document)["controller"];
  if (controller.is_null()) controller = nlohmann::json::object();
  if (!controller.is_object()) throw ConfigError("controller: must be an object, got " + Brief(controller));
  if (controller.contains("gains") && !controller["gains"].is_object()) {
    throw ConfigError("controller.gains: must be an object, got " + Brief(controller["gains"]));
  }
  if (auto it = gains_file.find("controller"); it != gains_file.end()) {
    ControlLaw law;
    if (!it->is_string() || !StringToControlLaw(it->get<std::string>(), &law)) {
      throw ConfigError(file_name + ": controller = " + Brief(*it) +
                        ": must be one of: time_synchronized, elementwise");
    }
    controller["law"] = *it;
  }
  auto gains = gains_file.find("gains");
  if (gains == gains_file.end()) throw ConfigError(file_name + ": gains: is required");
  // Validate in the file's own terms, so the message points at the file.
  ParseGains(JsonReader(*gains, file_name + ": gains"), Gains{});
  for (auto it = gains->begin(); it != gains->end(); ++it) controller["gains"][it.key()] = it.value();
}

Config LoadConfig(const std::string& path, const std::string& gains_path,
                  const std::vector<std::string>& overrides, nlohmann::json* resolved_document) {
  nlohmann::json document = LoadJsonFile(path);
  if (!gains_path.empty()) ApplyGainsFile(&document, LoadJsonFile(gains_path), gains_path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  Config config = ParseConfig(document);
  if (resolved_document) *resolved_document = ConfigToJson(config);
  return config;
}

}  // namespace tstune
