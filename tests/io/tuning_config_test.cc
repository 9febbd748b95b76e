// The config's "tuning" object (tstune/io/tuning_config.h): defaults, the round trip, and
// bad values named as tuning.<field>. (The algorithm-name lookup is not tested here: it
// belongs to the optimizer, which is being rewritten.)
#include "tstune/io/tuning_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tstune/errors.h"

namespace tstune {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const nlohmann::json& tuning) {
  try {
    ParseTuningSettings(tuning);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectSameSettings(const TuningSettings& a, const TuningSettings& b) {
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].name, b.parameters[i].name);
    EXPECT_EQ(a.parameters[i].lower, b.parameters[i].lower) << a.parameters[i].name;
    EXPECT_EQ(a.parameters[i].upper, b.parameters[i].upper) << a.parameters[i].name;
    EXPECT_EQ(a.parameters[i].scale, b.parameters[i].scale) << a.parameters[i].name;
  }
  for (int k = 0; k < kNumCostTerms; ++k) EXPECT_EQ(a.cost.weights[k], b.cost.weights[k]) << CostTermNames()[k];
  EXPECT_EQ(a.cost.aggregate, b.cost.aggregate);
  EXPECT_EQ(a.constraints.settling_bound_max, b.constraints.settling_bound_max);
  EXPECT_EQ(a.constraints.torque_peak_max, b.constraints.torque_peak_max);
  EXPECT_EQ(a.constraints.torque_peak_max_relative, b.constraints.torque_peak_max_relative);
  EXPECT_EQ(a.constraints.sync_spread_max, b.constraints.sync_spread_max);
  EXPECT_EQ(a.tuner.algorithm, b.tuner.algorithm);
  EXPECT_EQ(a.tuner.evaluations, b.tuner.evaluations);
  EXPECT_EQ(a.tuner.time_limit, b.tuner.time_limit);
  EXPECT_EQ(a.tuner.islands, b.tuner.islands);
  EXPECT_EQ(a.tuner.surrogate_batch, b.tuner.surrogate_batch);
  EXPECT_EQ(a.tuner.screening_share, b.tuner.screening_share);
  EXPECT_EQ(a.tuner.seed, b.tuner.seed);
  EXPECT_EQ(a.tuner.local, b.tuner.local);
  EXPECT_EQ(a.tuner.local_iterations, b.tuner.local_iterations);
  EXPECT_EQ(a.tuner.fd_step, b.tuner.fd_step);
  EXPECT_EQ(a.tuner.local_smooth, b.tuner.local_smooth);
  EXPECT_EQ(a.tuner.polish_share, b.tuner.polish_share);
  EXPECT_EQ(a.tuner.polish_after_per_gain, b.tuner.polish_after_per_gain);
  EXPECT_EQ(a.tuner.polish_step, b.tuner.polish_step);
}

TEST(ParseTuningSettings, AbsentOrEmptyGivesTheDefaults) {
  const TuningSettings defaults;
  ExpectSameSettings(ParseTuningSettings(nlohmann::json()), defaults);
  ExpectSameSettings(ParseTuningSettings(nlohmann::json::object()), defaults);
  EXPECT_EQ(defaults.parameters.size(), ParameterSpace::DefaultParameters(ControlLaw::kTimeSynchronized, true).size());
}

TEST(ParseTuningSettings, ReadsWhatItIsGiven) {
  const TuningSettings t = ParseTuningSettings({{"parameters", {{"zeta1", {{"min", 0.5}, {"max", 5.0}}}, {"p1", true}}},
                                                {"aggregate", "worst"},
                                                {"global", {{"evaluations", 40}, {"islands", 4}, {"batch", 6}}},
                                                {"local", {{"enabled", true}, {"iterations", 3}}},
                                                {"seed", 9}});
  ASSERT_EQ(t.parameters.size(), 2u);
  EXPECT_EQ(t.parameters[0].name, "zeta1");
  EXPECT_EQ(t.parameters[0].lower, 0.5);
  EXPECT_EQ(t.parameters[0].upper, 5.0);
  EXPECT_EQ(t.parameters[1].name, "p1");
  EXPECT_EQ(t.cost.aggregate, CostAggregate::kWorst);
  EXPECT_EQ(t.tuner.evaluations, 40);
  EXPECT_EQ(t.tuner.islands, 4);
  EXPECT_EQ(t.tuner.surrogate_batch, 6);
  EXPECT_TRUE(t.tuner.local);  // off by default
  EXPECT_EQ(t.tuner.local_iterations, 3);
  EXPECT_EQ(t.tuner.seed, 9u);
}

TEST(TuningSettingsToJson, RoundTrips) {
  const TuningSettings t = ParseTuningSettings(
      {{"weights", {{"iae", 2.0}}}, {"constraints", {{"torque_peak_max", 25.0}}}, {"local", {{"fd_step", 0.01}}}});
  ExpectSameSettings(ParseTuningSettings(TuningSettingsToJson(t)), t);
  ExpectSameSettings(ParseTuningSettings(TuningSettingsToJson(TuningSettings())), TuningSettings());
}

// The batch is written only when it is not the default, so that the resolved config (a
// history's identity) of a run made before the setting existed is unchanged.
TEST(TuningSettingsToJson, WritesTheSurrogateBatchOnlyWhenItIsNotTheDefault) {
  EXPECT_FALSE(TuningSettingsToJson(TuningSettings()).at("global").contains("batch"));
  const TuningSettings t = ParseTuningSettings({{"global", {{"batch", 2}}}});
  EXPECT_EQ(TuningSettingsToJson(t).at("global").at("batch"), 2);
  ExpectSameSettings(ParseTuningSettings(TuningSettingsToJson(t)), t);
}

// The screening share likewise: written only when it is not the default, read back.
TEST(TuningSettingsToJson, WritesTheScreeningShareOnlyWhenItIsNotTheDefault) {
  EXPECT_FALSE(TuningSettingsToJson(TuningSettings()).at("global").contains("screening"));
  const TuningSettings t = ParseTuningSettings({{"global", {{"screening", 0.0}}}});
  EXPECT_EQ(t.tuner.screening_share, 0.0);
  EXPECT_EQ(TuningSettingsToJson(t).at("global").at("screening"), 0.0);
  ExpectSameSettings(ParseTuningSettings(TuningSettingsToJson(t)), t);
}

TEST(ParseTuningSettings, BadValuesNameTuningDotField) {
  EXPECT_THAT(ErrorOf({{"seed", -1}}), HasSubstr("tuning.seed = -1: must be >= 0"));
  EXPECT_THAT(ErrorOf({{"seed", 1.5}}), HasSubstr("tuning.seed: must be an integer"));
  EXPECT_THAT(ErrorOf({{"aggregate", "median"}}),
              HasSubstr("tuning.aggregate = \"median\": must be one of: mean, worst"));
  EXPECT_THAT(ErrorOf({{"weights", {{"iae", -1.0}}}}), HasSubstr("tuning.weights.iae = -1.0: must be >= 0"));
  EXPECT_THAT(ErrorOf({{"global", {{"evaluations", 0}}}}),
              HasSubstr("tuning.global.evaluations = 0: must satisfy 1 <= evaluations <= 1000000"));
  EXPECT_THAT(ErrorOf({{"global", {{"islands", 65}}}}), HasSubstr("tuning.global.islands = 65"));
  EXPECT_THAT(ErrorOf({{"global", {{"batch", 0}}}}),
              HasSubstr("tuning.global.batch = 0: must satisfy 1 <= batch <= 64"));
  EXPECT_THAT(ErrorOf({{"global", {{"batch", 65}}}}), HasSubstr("tuning.global.batch = 65"));
  EXPECT_THAT(ErrorOf({{"global", {{"screening", 0.95}}}}),
              HasSubstr("tuning.global.screening = 0.95: must satisfy 0 <= screening <= 0.9 (0: no screening stage)"));
  EXPECT_THAT(ErrorOf({{"global", {{"screening", -0.1}}}}), HasSubstr("tuning.global.screening = -0.1"));
  // Checked before the narrowing to int: 2^32 + 2 is not 2.
  EXPECT_THAT(ErrorOf({{"global", {{"batch", 4294967298L}}}}), HasSubstr("tuning.global.batch = 4294967298"));
  EXPECT_THAT(ErrorOf({{"global", {{"islands", 4294967298L}}}}), HasSubstr("tuning.global.islands = 4294967298"));
  EXPECT_THAT(ErrorOf({{"local", {{"fd_step", 0.5}}}}), HasSubstr("tuning.local.fd_step = 0.5"));
  EXPECT_THAT(ErrorOf({{"local", {{"enabled", 1}}}}), HasSubstr("tuning.local.enabled: must be true or false"));
  EXPECT_THAT(ErrorOf({{"constraints", {{"torque_peak_max", 0.0}}}}),
              HasSubstr("tuning.constraints.torque_peak_max = 0.0: must be > 0"));
  EXPECT_THAT(ErrorOf({{"parameters", {{"zeta1", {{"min", 2.0}, {"max", 1.0}}}}}}),
              HasSubstr("tuning.parameters.zeta1.max = 1.0: must be > min 2.0"));
  EXPECT_THAT(ErrorOf({{"parameters", {{"zeta1", {{"scale", "cubic"}}}}}}),
              HasSubstr("tuning.parameters.zeta1.scale = \"cubic\""));
}

// With the observer off only the law's own gains are tuned by default, but a run that
// names the observer's (as every observer-less run resolved before laws had their own
// parameters did) still reads, and tunes them.
TEST(ParseTuningSettings, ObserverGainsNamedWithTheObserverOffAreTuned) {
  EXPECT_EQ(ParseTuningSettings(nlohmann::json::object(), ControlLaw::kComputedTorquePid, false).parameters.size(), 3u);
  const TuningSettings t =
      ParseTuningSettings({{"parameters", {{"kp", true}, {"gamma1", true}}}}, ControlLaw::kComputedTorquePid, false);
  ASSERT_EQ(t.parameters.size(), 2u);
  EXPECT_EQ(t.parameters[1].name, "gamma1");
}

TEST(ParseTuningSettings, UnknownKeysNameTheField) {
  EXPECT_THAT(ErrorOf({{"budget", 10}}), HasSubstr("tuning.budget: unknown key"));
  EXPECT_THAT(ErrorOf({{"local", {{"iters", 3}}}}), HasSubstr("tuning.local.iters: unknown key"));
  EXPECT_THAT(ErrorOf({{"parameters", {{"zeta9", true}}}}), HasSubstr("tuning.parameters.zeta9: unknown key"));
  EXPECT_THAT(ErrorOf(nlohmann::json::array()), HasSubstr("tuning: must be an object"));
}

}  // namespace
}  // namespace tstune
