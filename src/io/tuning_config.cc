#include "tstune/io/tuning_config.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include "io/gains_json.h"
#include "io/json_reader.h"
#include "tstune/io/serialization.h"
#include "tstune/optim/algorithms.h"
#include "tstune/sim/simulation_case.h"

namespace tstune {

namespace {

// The neural_blf law's kb is searched from 1.05 times the largest initial error.
constexpr double kBarrierMargin = 1.05;

std::vector<TunedParameter> ParseParameters(JsonReader* parent, ControlLaw law, bool observer) {
  if (!parent->Has("parameters")) {
    parent->Get("parameters");
    return ParameterSpace::DefaultParameters(law, observer);
  }
  JsonReader r = parent->Object("parameters");
  // Named, any of the law's gains may be tuned, the observer's too with the observer off
  // (runs made when an observer-less tuning searched all fourteen replay as they were).
  const std::vector<TunedParameter> defaults = ParameterSpace::DefaultParameters(law, true);
  std::vector<TunedParameter> out;
  for (const TunedParameter& d : defaults) {
    const nlohmann::json* v = r.Get(d.name);
    if (!v || (v->is_boolean() && !v->get<bool>())) continue;
    TunedParameter p = d;
    if (!v->is_boolean()) {
      JsonReader pr(*v, r.Field(d.name));
      p.lower = pr.Number("min", d.lower);
      p.upper = pr.Number("max", d.upper);
      const std::string scale = pr.String("scale", d.scale == ParameterScale::kLog ? "log" : "linear");
      Require(scale == "log" || scale == "linear", pr.Field("scale"), scale, "be one of: log, linear");
      p.scale = scale == "log" ? ParameterScale::kLog : ParameterScale::kLinear;
      pr.Finish();
      std::string rule;
      // ParameterSatisfiesRule fills rule: evaluate it before the message is built.
      const LawParameter& gain = *FindLawParameter(law, d.name);
      const bool lower_ok = ParameterSatisfiesRule(gain, p.lower, &rule);
      Require(lower_ok, pr.Field("min"), p.lower, "satisfy " + rule);
      const bool upper_ok = ParameterSatisfiesRule(gain, p.upper, &rule);
      Require(upper_ok, pr.Field("max"), p.upper, "satisfy " + rule);
      Require(p.upper > p.lower, pr.Field("max"), p.upper, "be > min " + Brief(p.lower));
      Require(p.scale == ParameterScale::kLinear || p.lower > 0.0, pr.Field("scale"), scale, "be linear when min <= 0");
    }
    out.push_back(p);
  }
  r.Finish();
  Require(!out.empty(), r.path(), nlohmann::json::object(), "name at least one gain to tune");
  return out;
}

}  // namespace

// About 65 lines: the "tuning" schema read field by field in file order, one or two
// lines a field; splitting it would scatter one schema over several functions.
TuningSettings ParseTuningSettings(const nlohmann::json& document, ControlLaw law, bool observer) {
  TuningSettings t;
  JsonReader r(document, "tuning");
  t.parameters = ParseParameters(&r, law, observer);

  JsonReader w = r.Object("weights");
  for (int k = 0; k < kNumCostTerms; ++k) {
    const char* name = CostTermNames()[k];
    t.cost.weights[k] = w.Number(name, t.cost.weights[k]);
    Require(t.cost.weights[k] >= 0.0, w.Field(name), t.cost.weights[k], "be >= 0");
  }
  w.Finish();
  double total = 0.0;
  for (double x : t.cost.weights) total += x;
  Require(total > 0.0, "tuning.weights", nlohmann::json::object(), "have at least one weight > 0");
  const std::string aggregate = r.String("aggregate", "mean");
  Require(StringToCostAggregate(aggregate, &t.cost.aggregate), r.Field("aggregate"), aggregate,
          "be one of: mean, worst");
  t.cost.spread_floor = r.Number("spread_floor", t.cost.spread_floor);
  Require(t.cost.spread_floor > 0.0, r.Field("spread_floor"), t.cost.spread_floor, "be > 0 [s]");
  t.cost.failure_penalty = r.Number("failure_penalty", t.cost.failure_penalty);
  Require(t.cost.failure_penalty > 0.0, r.Field("failure_penalty"), t.cost.failure_penalty, "be > 0");
  t.cost.nonconvergence_penalty = r.Number("nonconvergence_penalty", t.cost.nonconvergence_penalty);
  Require(t.cost.nonconvergence_penalty > 0.0, r.Field("nonconvergence_penalty"), t.cost.nonconvergence_penalty,
          "be > 0");
  if (r.Has("normalize_by")) {
    // {"law": ..., "gains": {...}}: that controller's metrics normalise the cost (compare-laws).
    JsonReader n = r.Object("normalize_by");
    const std::string law_name = n.String("law", ControlLawToString(ControlLaw::kTimeSynchronized));
    ControlLaw normalizer_law = ControlLaw::kTimeSynchronized;
    Require(StringToControlLaw(law_name, &normalizer_law), n.Field("law"), law_name, "be one of: " + ControlLawNames());
    t.cost.normalizer = ParseGains(n.Object("gains"), Gains(normalizer_law));
    n.Finish();
  } else {
    r.Get("normalize_by");
  }

  JsonReader c = r.Object("constraints");
  auto limit = [&](const char* key, double* out) {
    const nlohmann::json* v = c.Get(key);
    if (!v || v->is_null()) return;
    *out = AsNumber(*v, c.Field(key));
    Require(*out > 0.0, c.Field(key), *out, "be > 0 (null: no constraint)");
  };
  limit("settling_bound_max", &t.constraints.settling_bound_max);
  limit("torque_peak_max", &t.constraints.torque_peak_max);
  limit("torque_peak_max_relative", &t.constraints.torque_peak_max_relative);
  limit("sync_spread_max", &t.constraints.sync_spread_max);
  c.Finish();

  JsonReader g = r.Object("global");
  t.tuner.algorithm = g.String("algorithm", t.tuner.algorithm);
  Require(FindGlobalAlgorithm(t.tuner.algorithm) != nullptr, g.Field("algorithm"), t.tuner.algorithm,
          "be \"auto\" or one of " + GlobalAlgorithmNames());
  t.tuner.evaluations = g.Integer("evaluations", t.tuner.evaluations);
  Require(t.tuner.evaluations >= 1 && t.tuner.evaluations <= kMaxEvaluations, g.Field("evaluations"),
          t.tuner.evaluations, "satisfy 1 <= evaluations <= " + std::to_string(kMaxEvaluations));
  t.tuner.time_limit = g.Number("time_limit", t.tuner.time_limit);
  Require(t.tuner.time_limit >= 0.0, g.Field("time_limit"), t.tuner.time_limit, "be >= 0 [s] (0: none)");
  t.tuner.islands = g.Int("islands", t.tuner.islands);
  Require(t.tuner.islands >= 1 && t.tuner.islands <= 64, g.Field("islands"), t.tuner.islands,
          "satisfy 1 <= islands <= 64");
  Require(t.tuner.evaluations >= t.tuner.islands, g.Field("evaluations"), t.tuner.evaluations,
          "be >= tuning.global.islands " + std::to_string(t.tuner.islands));
  t.tuner.surrogate_batch = g.Int("batch", t.tuner.surrogate_batch);
  Require(t.tuner.surrogate_batch >= 1 && t.tuner.surrogate_batch <= kMaxSurrogateBatch, g.Field("batch"),
          t.tuner.surrogate_batch, "satisfy 1 <= batch <= " + std::to_string(kMaxSurrogateBatch));
  t.tuner.screening_share = g.Number("screening", t.tuner.screening_share);
  Require(t.tuner.screening_share >= 0.0 && t.tuner.screening_share <= 0.9, g.Field("screening"),
          t.tuner.screening_share, "satisfy 0 <= screening <= 0.9 (0: no screening stage)");
  g.Finish();

  JsonReader p = r.Object("polish");
  t.tuner.polish_share = p.Number("share", t.tuner.polish_share);
  Require(t.tuner.polish_share >= 0.0 && t.tuner.polish_share <= 0.9, p.Field("share"), t.tuner.polish_share,
          "satisfy 0 <= share <= 0.9");
  t.tuner.polish_after_per_gain = p.Int("after_per_gain", t.tuner.polish_after_per_gain);
  Require(t.tuner.polish_after_per_gain >= 0 && t.tuner.polish_after_per_gain <= 100000, p.Field("after_per_gain"),
          t.tuner.polish_after_per_gain, "satisfy 0 <= after_per_gain <= 100000");
  t.tuner.polish_step = p.Number("step", t.tuner.polish_step);
  Require(t.tuner.polish_step >= 0.0 && t.tuner.polish_step <= 0.5, p.Field("step"), t.tuner.polish_step,
          "satisfy 0 <= step <= 0.5 (0: NLopt's default)");
  p.Finish();

  JsonReader l = r.Object("local");
  t.tuner.local = l.Boolean("enabled", t.tuner.local);
  t.tuner.local_iterations = l.Int("iterations", t.tuner.local_iterations);
  Require(t.tuner.local_iterations >= 1, l.Field("iterations"), t.tuner.local_iterations, "be >= 1");
  t.tuner.fd_step = l.Number("fd_step", t.tuner.fd_step);
  Require(t.tuner.fd_step > 0.0 && t.tuner.fd_step < 0.25, l.Field("fd_step"), t.tuner.fd_step,
          "satisfy 0 < fd_step < 0.25");
  const std::string residuals = l.String("residuals", t.tuner.local_smooth ? "smooth" : "cost");
  Require(residuals == "smooth" || residuals == "cost", l.Field("residuals"), residuals, "be \"smooth\" or \"cost\"");
  t.tuner.local_smooth = residuals == "smooth";
  l.Finish();

  t.tuner.seed = r.Seed("seed", t.tuner.seed);
  r.Finish();
  return t;
}

TuningSettings ParseTuningSettings(const Config& config) {
  TuningSettings t = ParseTuningSettings(config.tuning, config.controller.law(), config.controller.observer);
  const std::string law = ControlLawToString(config.controller.law());
  Require(t.constraints.settling_bound_max == 0.0 || HasSurfaceGains(config.controller.law()),
          "tuning.constraints.settling_bound_max", t.constraints.settling_bound_max,
          "be absent for the " + law + " law: only the time_synchronized and elementwise laws have the bound");
  if (t.cost.normalizer && t.cost.normalizer->law() == ControlLaw::kNeuralBlf) {
    const double floor = LargestInitialError(config.scenarios);
    std::ostringstream rule;
    rule << "satisfy kb > max |e_i(0)| = " << floor << " (the barrier must hold at t = 0)";
    Require((*t.cost.normalizer)["kb"] > floor, "tuning.normalize_by.gains.kb", (*t.cost.normalizer)["kb"], rule.str());
  }
  if (config.controller.law() != ControlLaw::kNeuralBlf) return t;
  // A kb at or below an initial error breaks the barrier at t = 0: no box may reach it.
  // A min the config gives must be above it; the default box starts at 1.05 times it
  // (and reaches ten times that when its own top is lower).
  const double floor = LargestInitialError(config.scenarios);
  const nlohmann::json* given = nullptr;
  if (config.tuning.is_object() && config.tuning.contains("parameters") && config.tuning["parameters"].is_object() &&
      config.tuning["parameters"].contains("kb") && config.tuning["parameters"]["kb"].is_object()) {
    given = &config.tuning["parameters"]["kb"];
  }
  for (TunedParameter& p : t.parameters) {
    if (p.name != "kb") continue;
    std::ostringstream rule;
    rule << "be > max |e_i(0)| = " << floor << " (the barrier must hold at t = 0)";
    if (given && given->contains("min")) {
      Require(p.lower > floor, "tuning.parameters.kb.min", p.lower, rule.str());
      continue;
    }
    p.lower = std::max(p.lower, kBarrierMargin * floor);
    if (given && given->contains("max")) {
      std::ostringstream above;
      above << "be > " << p.lower << " (1.05 max |e_i(0)|, where the box for kb starts)";
      Require(p.upper > p.lower, "tuning.parameters.kb.max", p.upper, above.str());
    } else if (p.upper <= p.lower) {
      p.upper = 10.0 * p.lower;
    }
  }
  return t;
}

nlohmann::json TuningSettingsToJson(const TuningSettings& t) {
  nlohmann::json parameters = nlohmann::json::object();
  for (const TunedParameter& p : t.parameters) {
    parameters[p.name] = {
        {"min", p.lower}, {"max", p.upper}, {"scale", p.scale == ParameterScale::kLog ? "log" : "linear"}};
  }
  nlohmann::json weights = nlohmann::json::object();
  for (int k = 0; k < kNumCostTerms; ++k) weights[CostTermNames()[k]] = t.cost.weights[k];
  auto limit = [](double v) { return v > 0.0 ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json local = {
      {"enabled", t.tuner.local}, {"iterations", t.tuner.local_iterations}, {"fd_step", t.tuner.fd_step}};
  // Written only when not the default: resolved configs of runs made before it existed stay the same.
  const TuningSettings defaults;
  if (t.tuner.local_smooth != defaults.tuner.local_smooth)
    local["residuals"] = t.tuner.local_smooth ? "smooth" : "cost";
  nlohmann::json normalize_by;
  if (t.cost.normalizer) {
    normalize_by = {{"law", ControlLawToString(t.cost.normalizer->law())}, {"gains", GainsToJson(*t.cost.normalizer)}};
  }
  nlohmann::json json = {{"parameters", parameters},
                         {"weights", weights},
                         {"aggregate", CostAggregateToString(t.cost.aggregate)},
                         {"spread_floor", t.cost.spread_floor},
                         {"failure_penalty", t.cost.failure_penalty},
                         {"nonconvergence_penalty", t.cost.nonconvergence_penalty},
                         {"constraints",
                          {{"settling_bound_max", limit(t.constraints.settling_bound_max)},
                           {"torque_peak_max", limit(t.constraints.torque_peak_max)},
                           {"torque_peak_max_relative", limit(t.constraints.torque_peak_max_relative)},
                           {"sync_spread_max", limit(t.constraints.sync_spread_max)}}},
                         {"global",
                          {{"algorithm", t.tuner.algorithm},
                           {"evaluations", t.tuner.evaluations},
                           {"time_limit", t.tuner.time_limit},
                           {"islands", t.tuner.islands}}},
                         {"local", local},
                         {"seed", t.tuner.seed}};
  // Written only when not the default, like the polish stage below: the resolved configs
  // (history identities) of runs made before it existed stay the same.
  if (t.tuner.surrogate_batch != defaults.tuner.surrogate_batch) json["global"]["batch"] = t.tuner.surrogate_batch;
  if (t.tuner.screening_share != defaults.tuner.screening_share) json["global"]["screening"] = t.tuner.screening_share;
  if (!normalize_by.is_null()) json["normalize_by"] = normalize_by;
  // The same for the polish stage: a run made before it existed, or at a budget too small
  // for it, keeps its resolved config (the history's identity) and replays unchanged.
  if (t.tuner.polish_share != defaults.tuner.polish_share ||
      t.tuner.polish_after_per_gain != defaults.tuner.polish_after_per_gain ||
      t.tuner.polish_step != defaults.tuner.polish_step) {
    json["polish"] = {{"share", t.tuner.polish_share},
                      {"after_per_gain", t.tuner.polish_after_per_gain},
                      {"step", t.tuner.polish_step}};
  }
  return json;
}

void CheckNormalizer(const Config& config, const TuningSettings& settings) {
  if (!settings.cost.normalizer) return;
  const std::vector<SimulationCase> cases =
      MakeCases(config.arm, config.controller, config.scenarios, config.metrics, config.engine);
  for (size_t s = 0; s < cases.size(); ++s) {
    const Metrics m = RunCase(cases[s], *settings.cost.normalizer);
    if (m.status != SimulationStatus::kCompleted) {
      throw ConfigError("tuning.normalize_by: its run ends " + std::string(SimulationStatusToString(m.status)) +
                        " on scenario " + config.scenarios[s].name + ": it cannot normalise the cost");
    }
  }
}

}  // namespace tstune
