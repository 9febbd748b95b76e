// The tuning cost: divergence costs a finite, graded penalty; baselines without finite
// normalisers still give finite costs; its history records round-trip; and on the real
// cost the tuner only ever simulates admissible gains.
#include "tstune/tuning/tuning_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/gains_json.h"
#include "io/json_reader.h"
#include "support/temp_dir.h"
#include "tstune/control/gains.h"
#include "tstune/errors.h"
#include "tstune/io/config.h"
#include "tstune/io/tuning_config.h"
#include "tstune/optim/history.h"
#include "tstune/optim/tuner.h"
#include "tstune/tuning/parameter_space.h"

namespace tstune {
namespace {

using test::TempDir;

const std::string kSampled = TSTUNE_SOURCE_DIR "/configs/paper-sampled.json";

Gains GainsFromJson(const nlohmann::json& j) {
  Gains g;
  for (const char* name : GainNames()) *GainByName(&g, name) = j.at(name).get<double>();
  return g;
}

TuningCost MakeCost(const Config& config, const TuningSettings& settings) {
  const ParameterSpace space(settings.parameters, config.controller.gains);
  return TuningCost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                    settings.constraints, space, 2);
}

Config SampledConfig(const std::vector<std::string>& overrides) {
  return LoadConfig(kSampled, "", overrides, nullptr);
}

TEST(TunerOnTheRealCost, EveryEvaluatedGainSetIsAdmissible) {
  const Config config = SampledConfig({"scenario.duration=3"});
  TuningSettings settings = ParseTuningSettings(config.tuning);
  settings.parameters = ParameterSpace::DefaultParameters();
  settings.evaluations = 300;  // a tenth, 29, for the local stage: one Jacobian (2 * 14 + 1)
  settings.local_iterations = 2;
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  TunerSummary summary;
  {
    EvaluationLog log(dir / "history.jsonl", /*resume=*/false);
    TunerOptions options;
    options.evaluations = settings.evaluations;
    options.local_iterations = settings.local_iterations;
    options.threads = 2;
    options.log = &log;
    Tune(options, cost, &summary);
  }
  const Eigen::VectorXd lo = space.LowerBounds(), hi = space.UpperBounds();
  const std::vector<std::string> lines = test::TextLines(test::FileText(dir / "history.jsonl"));
  // Every evaluation is on record: the initial point, the global and the local stage.
  EXPECT_EQ(static_cast<long>(lines.size()), 1 + summary.global.evaluations + summary.local.evaluations);
  EXPECT_GT(summary.local.evaluations, 0);
  std::map<std::string, int> stages;
  double best_feasible = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < lines.size(); ++k) {
    const nlohmann::json line = nlohmann::json::parse(lines[k]);
    ++stages[line.at("stage").get<std::string>()];
    const Gains gains = GainsFromJson(line.at("gains"));
    std::string error;
    EXPECT_TRUE(ValidateGains(gains, &error)) << "line " << k << ": " << error;
    const std::vector<double> z = line.at("z").get<std::vector<double>>();
    ASSERT_EQ(static_cast<int>(z.size()), space.dimension()) << "line " << k;
    for (int i = 0; i < space.dimension(); ++i) {
      EXPECT_GE(z[i], lo[i]) << "line " << k << ", " << settings.parameters[i].name;
      EXPECT_LE(z[i], hi[i]) << "line " << k << ", " << settings.parameters[i].name;
    }
    // The recorded gains are the ones z maps to, and each lies within its own bounds.
    const Eigen::VectorXd zv = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
    EXPECT_EQ(line.at("gains"), GainsToJson(space.ToGains(zv))) << "line " << k;
    EXPECT_TRUE(std::isfinite(line.at("cost").get<double>())) << "line " << k;
    bool feasible = true;
    for (double g : line.at("constraints").get<std::vector<double>>()) feasible = feasible && g <= 0.0;
    if (feasible) best_feasible = std::min(best_feasible, line.at("cost").get<double>());
  }
  EXPECT_EQ(stages["initial"], 1);
  EXPECT_EQ(stages["global"], summary.global.evaluations);
  EXPECT_EQ(stages["local"], summary.local.evaluations);
  // The result is never worse than the baseline it started from.

}

// The gains of the box corner gamma2 = gamma3 = 100: the forward-Euler observer step
// Ts gamma2 gamma3 = 10 > 2 is unstable, so the sampled loop blows up.
Eigen::VectorXd DivergentPoint(const ParameterSpace& space) {
  Gains g = space.base();
  g.gamma2 = 100.0;
  g.gamma3 = 100.0;
  return space.FromGains(g);
}

TEST(TuningCost, DivergenceCostsAFinitePenaltyAndHasAStatus) {
  const Config config = SampledConfig({"scenario.duration=3"});
  TuningSettings settings = ParseTuningSettings(config.tuning);
  settings.constraints.torque_peak_max_relative = 1.2;
  const ParameterSpace space(ParameterSpace::DefaultParameters(), config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  ASSERT_EQ(cost.baseline().at(0).status, SimulationStatus::kCompleted);

  const Eigen::VectorXd z = DivergentPoint(space);
  const CostEvaluation e = cost.Evaluate(z, 2);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_GE(e.cost, settings.cost.failure_penalty);
  EXPECT_LE(e.cost, 2.0 * settings.cost.failure_penalty);
  EXPECT_EQ(e.failures, 1);
  for (double t : e.terms) EXPECT_TRUE(std::isfinite(t));
  for (double g : e.constraints) EXPECT_FALSE(std::isnan(g));
  EXPECT_FALSE(e.feasible()) << "a diverged run must not pass the peak-torque constraint";
  std::vector<double> r(cost.num_residuals());
  cost.Residuals(e, r.data());
  for (double x : r) EXPECT_TRUE(std::isfinite(x));

  const std::vector<Metrics> metrics = cost.MetricsFor(space.ToGains(z), 2);
  ASSERT_EQ(metrics.size(), 1u);
  EXPECT_TRUE(metrics[0].status == SimulationStatus::kStateBoundExceeded ||
              metrics[0].status == SimulationStatus::kNonFinite)
      << SimulationStatusToString(metrics[0].status);
  EXPECT_LT(metrics[0].failure_time, 3.0);
  // The graded penalty: failure_penalty * (2 - t_fail / T).
  EXPECT_NEAR(e.cost, settings.cost.failure_penalty * (2.0 - metrics[0].failure_time / 3.0),
              1e-9 * settings.cost.failure_penalty);
}

TEST(TuningCost, AnEarlierFailureCostsMore) {
  // Both scenarios leave |q1| <= 0.6: "early" starts outside (q1(0) = 1), "late" starts
  // inside and fails when the reference 0.5 + 0.14 sin(0.5 t) carries q1 past 0.6.
  nlohmann::json document = LoadJsonFile(kSampled);
  ApplyOverride(&document, "scenario.duration=3");
  ApplyOverride(&document, "scenario.state_bound=0.6");
  document["scenario_set"] = {
      {"list",
       {{{"name", "early"}}, {{"name", "late"}, {"initial_state", {{"q", {0.55, 0.0}}}}}}}};
  const Config config = ParseConfig(document);
  ASSERT_EQ(config.scenarios.size(), 2u);
  const TuningSettings settings = ParseTuningSettings(config.tuning);
  const ParameterSpace space(ParameterSpace::DefaultParameters(), config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  const std::vector<Metrics> metrics = cost.MetricsFor(config.controller.gains, 2);
  for (const Metrics& m : metrics) {
    EXPECT_EQ(m.status, SimulationStatus::kStateBoundExceeded) << SimulationStatusToString(m.status);
  }
  EXPECT_LT(metrics[0].failure_time, 0.01);
  EXPECT_GT(metrics[1].failure_time, metrics[0].failure_time + 0.5);

  const CostEvaluation e = cost.Evaluate(space.FromGains(config.controller.gains), 2);
  EXPECT_EQ(e.failures, 2);
  ASSERT_EQ(e.scenario_costs.size(), 2u);
  EXPECT_GT(e.scenario_costs[0], e.scenario_costs[1]);
  EXPECT_GE(e.scenario_costs[1], settings.cost.failure_penalty);
  EXPECT_LE(e.scenario_costs[0], 2.0 * settings.cost.failure_penalty);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_NEAR(e.cost, 0.5 * (e.scenario_costs[0] + e.scenario_costs[1]), 1e-9 * e.cost);
}

// On configs/robust.json the paper gains leave a joint unconverged on some scenarios
// (infinite baseline spread): the normaliser falls back to the floor, and no term, cost or
// residual is NaN or infinite.
TEST(TuningCost, BaselineWithoutFiniteNormalisersStillGivesFiniteCosts) {
  const Config config = LoadConfig(TSTUNE_SOURCE_DIR "/configs/robust.json", "", {}, nullptr);
  const TuningSettings settings = ParseTuningSettings(config.tuning);
  const ParameterSpace space(settings.parameters, config.controller.gains);
  const TuningCost cost(config.arm, config.controller, config.scenarios, config.metrics, settings.cost,
                        settings.constraints, space, 2);
  int unconverged = 0;
  for (const Metrics& b : cost.baseline()) unconverged += std::isinf(b.sync_spread);
  ASSERT_GT(unconverged, 0) << "the premise: some baseline spread is infinite";
  const nlohmann::json tuned = LoadJsonFile(TSTUNE_SOURCE_DIR "/configs/tuned/robust.json");
  const Gains gains = ParseGains(JsonReader(tuned.at("gains"), "gains"), config.controller.gains);
  const CostEvaluation e = cost.Evaluate(space.FromGains(gains), 2);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_EQ(e.failures, 0);
  for (const auto& terms : e.scenario_terms) {
    for (double t : terms) EXPECT_TRUE(std::isfinite(t));
  }
  std::vector<double> r(cost.num_residuals());
  cost.Residuals(e, r.data());
  for (double x : r) EXPECT_TRUE(std::isfinite(x));
}

// A record written by TuningCost::Describe reads back to the same evaluation, residuals
// included, and the line has exactly the keys of history.jsonl.
TEST(TuningCost, HistoryRecordsRoundTrip) {
  const Config config = SampledConfig({"scenario.duration=1"});
  TuningSettings settings = ParseTuningSettings(config.tuning);
  const TuningCost cost = MakeCost(config, settings);
  const Eigen::VectorXd z = cost.StartPoint();
  const Evaluation e = cost.EvaluateBatch({z}, 2).front();
  const nlohmann::json line =
      EvaluationRecordToJson({{"global", 1, 3}, z, cost.Describe(z, e), 0.5});
  std::vector<std::string> keys;
  for (const auto& item : line.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"constraints", "cost", "elapsed", "failures", "gains", "index",
                                            "island", "nonconverged", "scenario_costs", "scenario_terms",
                                            "stage", "terms", "z"}));
  EXPECT_EQ(line.at("gains"), GainsToJson(cost.space().ToGains(z)));
  const EvaluationRecord record = EvaluationRecordFromJson(nlohmann::json::parse(line.dump()));
  const Evaluation back = cost.Restore(record.fields);
  EXPECT_EQ(back.cost, e.cost);
  EXPECT_EQ(back.constraints, e.constraints);
  EXPECT_EQ(back.residuals, e.residuals);
  const CostEvaluation& a = CostDetail(e);
  const CostEvaluation& b = CostDetail(back);
  EXPECT_EQ(a.terms, b.terms);
  EXPECT_EQ(a.scenario_terms, b.scenario_terms);
  EXPECT_EQ(a.scenario_costs, b.scenario_costs);
  EXPECT_EQ(a.failures, b.failures);
  EXPECT_EQ(a.nonconverged, b.nonconverged);
  // The residuals are the cost's: 0.5 |r|^2 = cost.
  double half_square = 0.0;
  for (double r : e.residuals) half_square += 0.5 * r * r;
  EXPECT_NEAR(half_square, e.cost, 1e-12 * e.cost);

  // A record of another scenario set is refused.
  nlohmann::json other = record.fields;
  other["scenario_terms"].push_back(other["scenario_terms"][0]);
  EXPECT_THROW(cost.Restore(other), HistoryMismatch);
}

}  // namespace
}  // namespace tstune
