#include "io/scenario_set.h"

#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "io/json_reader.h"
#include "io/scenario_json.h"

namespace tstune {
namespace {

struct Range {
  double min = 0.0, max = 0.0;
  bool set = false;
};

Range ReadRange(JsonReader* parent, const std::string& key) {
  Range range;
  if (!parent->Has(key)) {
    parent->Get(key);
    return range;
  }
  JsonReader r = parent->Object(key);
  range.min = r.RequiredNumber("min");
  range.max = r.RequiredNumber("max");
  Require(range.max >= range.min, r.Field("max"), range.max, "be >= min " + Brief(range.min));
  r.Finish();
  range.set = true;
  return range;
}

Scenario ParseVariation(const nlohmann::json& patch, const Scenario& base, const ArmShape& arm, const std::string& path,
                        const std::string& default_name) {
  nlohmann::json document = ScenarioToJson(base);
  document["name"] = default_name;
  document.merge_patch(patch);
  // Errors name the variation's own field: re-run the checks on the patch's keys first.
  JsonReader(patch, path);  // must be an object
  return ParseScenario(JsonReader(document, path), base, arm);
}

}  // namespace

std::vector<Scenario> BuildScenarioSet(const nlohmann::json& set_document, const Scenario& base, const ArmShape& arm) {
  if (set_document.is_null()) return {base};
  const int dof = arm.dof;
  JsonReader r(set_document, "scenario_set");
  r.SetArm(arm.name);
  std::vector<Scenario> out;
  if (r.Has("list") == r.Has("generate")) {
    throw ConfigError("scenario_set: must have exactly one of \"list\" or \"generate\"");
  }
  if (const nlohmann::json* list = r.Get("list")) {
    if (!list->is_array() || list->empty()) {
      throw ConfigError("scenario_set.list: must be a non-empty array of scenario objects");
    }
    for (size_t i = 0; i < list->size(); ++i) {
      out.push_back(ParseVariation((*list)[i], base, arm, "scenario_set.list." + std::to_string(i),
                                   base.name + "-" + std::to_string(i)));
    }
  }
  if (r.Has("generate")) {
    JsonReader g = r.Object("generate");
    const long count = g.Integer("count", 16);
    Require(count >= 1 && count <= 10000, g.Field("count"), count, "satisfy 1 <= count <= 10000");
    const std::uint64_t seed = g.Seed("seed", 1);
    const bool include_base = g.Boolean("include_base", false);
    Eigen::VectorXd q_min = base.initial_q, q_max = base.initial_q;
    if (g.Has("initial_q")) {
      JsonReader box = g.Object("initial_q");
      q_min = box.Vector("min", base.initial_q, dof);
      q_max = box.Vector("max", base.initial_q, dof);
      for (int i = 0; i < dof; ++i) {
        Require(q_max[i] >= q_min[i], box.Field("max") + "." + std::to_string(i), q_max[i],
                "be >= min " + Brief(q_min[i]));
      }
      box.Finish();
    } else {
      g.Get("initial_q");
    }
    const Range payload = ReadRange(&g, "payload_mass");
    const Range inertia = ReadRange(&g, "inertia_scale");
    const Range onset = ReadRange(&g, "fault_onset_shift");
    const Range severity = ReadRange(&g, "fault_severity_scale");
    JsonReader noise = g.Object("sensor_noise");
    const double position_std = noise.Number("position_std", 0.0);
    Require(position_std >= 0.0, noise.Field("position_std"), position_std, "be >= 0 [rad]");
    const double velocity_std = noise.Number("velocity_std", 0.0);
    Require(velocity_std >= 0.0, noise.Field("velocity_std"), velocity_std, "be >= 0 [rad/s]");
    noise.Finish();
    g.Finish();

    if (include_base) out.push_back(base);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto draw = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
    const nlohmann::json base_faults = ScenarioToJson(base)["faults"];  // once, not per scenario
    for (long k = 0; k < count; ++k) {
      nlohmann::json patch;
      const std::string name = base.name + "-" + std::to_string(k);
      patch["name"] = name;
      std::vector<double> q(dof);
      for (int i = 0; i < dof; ++i) q[i] = draw(q_min[i], q_max[i]);
      patch["initial_state"]["q"] = q;
      if (payload.set) patch["plant"]["payload_mass"] = draw(payload.min, payload.max);
      if (inertia.set) patch["plant"]["inertia_scale"] = draw(inertia.min, inertia.max);
      if ((onset.set || severity.set) && !base.faults.faults().empty()) {
        nlohmann::json faults = nlohmann::json::array();
        for (nlohmann::json f : base_faults) {
          if (onset.set) f["onset"] = std::max(0.0, f["onset"].get<double>() + draw(onset.min, onset.max));
          if (severity.set) {
            const double lost = 1.0 - f["effectiveness"].get<double>();
            f["effectiveness"] = std::clamp(1.0 - lost * draw(severity.min, severity.max), 0.0, 1.0);
          }
          faults.push_back(f);
        }
        patch["faults"] = faults;
      }
      if (position_std > 0.0 || velocity_std > 0.0) {
        patch["sensor_noise"] = {
            {"seed", static_cast<long>(rng() >> 1)}, {"position_std", position_std}, {"velocity_std", velocity_std}};
      }
      out.push_back(ParseVariation(patch, base, arm, "scenario_set.generate", name));
    }
  }
  r.Finish();
  // Names key the per-scenario rows of every output: two alike would be one row.
  std::set<std::string> names;
  for (const Scenario& s : out) {
    if (!names.insert(s.name).second) {
      throw ConfigError("scenario_set: two scenarios are named \"" + s.name + "\"; give each its own name");
    }
  }
  return out;
}

}  // namespace tstune
