#include "io/scenario_json.h"

#include <limits>

#include <cctype>
#include <cmath>
#include <string>
#include <vector>

namespace tstune {
namespace {

nlohmann::json ToJsonArray(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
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
    Require(joint >= 1 && joint <= dof, t.Field("joint"), joint, "be a joint number from 1 to " + std::to_string(dof));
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
    Require(f.smoothing_velocity[i] > 0.0, r.Field("smoothing_velocity") + k, f.smoothing_velocity[i], "be > 0");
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
    Require(joint >= 1 && joint <= dof, r.Field("joint"), joint, "be a joint number from 1 to " + std::to_string(dof));
    Require(joints.insert(static_cast<int>(joint)).second, r.Field("joint"), joint,
            "not repeat the joint of another fault");
    f.joint = static_cast<int>(joint - 1);
    f.onset = r.RequiredNumber("onset");
    Require(f.onset >= 0.0, r.Field("onset"), f.onset, "be >= 0");
    f.effectiveness = r.Number("effectiveness", 1.0);
    Require(f.effectiveness >= 0.0 && f.effectiveness <= 1.0, r.Field("effectiveness"), f.effectiveness,
            "satisfy 0 <= effectiveness <= 1");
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

}  // namespace

Scenario DefaultScenario(int dof) {
  if (dof == 2) return Scenario::Paper();
  Scenario s;
  s.reference = Waveform(dof);
  s.disturbance = Waveform(dof);
  s.friction = Friction::Default(dof);
  s.initial_q = s.initial_qd = s.initial_observer_error = Eigen::VectorXd::Zero(dof);
  return s;
}

// Names become directory names and plot titles: nothing a shell or gnuplot would read.
bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 100 || name == "." || name == "..") return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

ArmShape ArmShape::OfJoints(int dof) {
  ArmShape shape;
  shape.dof = dof;
  shape.effort_limit = Eigen::VectorXd::Constant(dof, std::numeric_limits<double>::infinity());
  for (int i = 0; i < dof; ++i) shape.joint_names.push_back(std::to_string(i + 1));
  return shape;
}

ArmShape ShapeOf(const ArmModel& arm) {
  ArmShape shape;
  shape.dof = arm.dof();
  const ArmDescription d = arm.Description();
  shape.name =
      "the " + std::to_string(shape.dof) + "-joint arm " + (d.model == "urdf" ? d.Source() : "'" + d.model + "'");
  shape.effort_limit.resize(shape.dof);
  const std::vector<JointInfo> joints = arm.Joints();
  for (int i = 0; i < shape.dof; ++i) {
    shape.effort_limit[i] = joints[i].effort_limit;
    shape.joint_names.push_back(joints[i].name);
  }
  shape.takes_payload_offset = d.model == "urdf";
  return shape;
}

// About 65 lines: the "scenario" schema field by field in file order (the parts with
// structure of their own, waveforms, friction and faults, have their own functions).
Scenario ParseScenario(JsonReader r, const Scenario& d, const ArmShape& arm) {
  const int dof = arm.dof;
  r.SetArm(arm.name);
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
  Require(ts <= s.duration, r.Field("sample_rate"), s.sample_rate,
          "give at least one sample in scenario.duration " + Brief(s.duration) + " s");
  const double samples = std::round(s.duration / ts);
  Require(samples >= 1.0 && std::abs(samples * ts - s.duration) <= 1e-9 * s.duration, r.Field("duration"), s.duration,
          "be a whole number of sample periods " + Brief(ts) + " s");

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
  s.plant.payload_offset = plant.Vector("payload_offset", d.plant.payload_offset, 3);
  Require(arm.takes_payload_offset || s.plant.payload_offset.isZero(0.0), plant.Field("payload_offset"),
          ToJsonArray(s.plant.payload_offset),
          "be [0, 0, 0] for the two-link arm (its payload sits at the tip of link 2); a URDF arm takes an offset");
  s.plant.inertia_scale = plant.Number("inertia_scale", d.plant.inertia_scale);
  Require(s.plant.inertia_scale > 0.0, plant.Field("inertia_scale"), s.plant.inertia_scale, "be > 0");
  plant.Finish();

  JsonReader noise = r.Object("sensor_noise");
  s.noise.seed = noise.Seed("seed", d.noise.seed);
  s.noise.position_std = noise.Number("position_std", d.noise.position_std);
  Require(s.noise.position_std >= 0.0, noise.Field("position_std"), s.noise.position_std, "be >= 0 [rad]");
  s.noise.velocity_std = noise.Number("velocity_std", d.noise.velocity_std);
  Require(s.noise.velocity_std >= 0.0, noise.Field("velocity_std"), s.noise.velocity_std, "be >= 0 [rad/s]");
  noise.Finish();
  Require(!s.noise.enabled() || s.mode == SimulationMode::kSampled, noise.Field("position_std"), s.noise.position_std,
          "be 0 unless scenario.mode = sampled (noise is a measurement effect)");

  if (const nlohmann::json* limit = r.Get("torque_limit"); limit && limit->is_string()) {
    Require(*limit == "urdf", r.Field("torque_limit"), *limit, "be a number, an array, null, or \"urdf\"");
    for (int i = 0; i < dof; ++i) {
      Require(std::isfinite(arm.effort_limit[i]) && arm.effort_limit[i] > 0.0, r.Field("torque_limit"), *limit,
              "take effort limits > 0 from the arm, and joint '" + arm.joint_names[i] + "' of " + arm.name + " has " +
                  (std::isfinite(arm.effort_limit[i]) ? Brief(arm.effort_limit[i]) : std::string("none")));
    }
    s.torque_limit = arm.effort_limit;
  } else if (limit && !limit->is_null()) {
    s.torque_limit = limit->is_number() ? Eigen::VectorXd::Constant(dof, AsNumber(*limit, r.Field("torque_limit")))
                                        : AsVector(*limit, r.Field("torque_limit"), dof, arm.name);
    for (int i = 0; i < dof; ++i) {
      Require(s.torque_limit[i] > 0.0, r.Field("torque_limit") + "." + std::to_string(i), s.torque_limit[i],
              "be > 0 [N m] (null: no limit)");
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
  // Written only when set: resolved configs of runs made before it existed stay the same.
  if (!s.plant.payload_offset.isZero(0.0)) j["plant"]["payload_offset"] = ToJsonArray(s.plant.payload_offset);
  j["sensor_noise"] = {
      {"seed", s.noise.seed}, {"position_std", s.noise.position_std}, {"velocity_std", s.noise.velocity_std}};
  j["torque_limit"] = s.torque_limit.size() ? ToJsonArray(s.torque_limit) : nlohmann::json();
  j["state_bound"] = s.state_bound;
  return j;
}

}  // namespace tstune
