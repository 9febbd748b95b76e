// The config schema (tstune/io/config.h): parse and write back, strictness (unknown keys
// name the field), --set overrides and gains files.
#include "tstune/io/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/config_error.h"

#include <string>

#include <nlohmann/json.hpp>

#include "io/json_reader.h"
#include "tstune/control/gains.h"

namespace tstune {
namespace {

using ::testing::HasSubstr;

using test::ErrorOf;

nlohmann::json Committed(const std::string& name) {
  return LoadJsonFile(TSTUNE_SOURCE_DIR "/configs/" + name + ".json");
}

TEST(ParseConfig, EmptyDocumentIsThePaper) {
  const Config c = ParseConfig(nlohmann::json::object());
  EXPECT_EQ(c.name, "paper");
  EXPECT_EQ(c.controller.law(), ControlLaw::kTimeSynchronized);
  EXPECT_TRUE(c.controller.observer);
  EXPECT_EQ(c.controller.gains["zeta2"], Gains{}["zeta2"]);
  EXPECT_EQ(c.scenario.mode, SimulationMode::kIdeal);
  EXPECT_EQ(c.scenario.initial_q, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(c.scenario.faults.faults().size(), 2u);
  ASSERT_EQ(c.scenarios.size(), 1u) << "no scenario_set: the base scenario alone";
  EXPECT_EQ(c.scenarios[0].name, c.scenario.name);
  EXPECT_EQ(c.metrics.window_end, 10.0) << "the window closes at the first fault";
}

TEST(ConfigToJson, RoundTripsEveryCommittedConfig) {
  for (const std::string name : {"paper", "paper-sampled", "robust"}) {
    const Config c = ParseConfig(Committed(name));
    const nlohmann::json written = ConfigToJson(c);
    EXPECT_EQ(ConfigToJson(ParseConfig(written)), written) << name;
    EXPECT_EQ(written["name"], name);
  }
}

TEST(ConfigToJson, WritesEveryDefaultOut) {
  const nlohmann::json j = ConfigToJson(ParseConfig(nlohmann::json::object()));
  for (const std::string& gain : GainNames(ControlLaw::kTimeSynchronized))
    EXPECT_TRUE(j["controller"]["gains"].contains(gain)) << gain;
  for (const char* key : {"duration", "dt", "mode", "sample_rate", "initial_state", "reference", "disturbance",
                          "friction", "faults", "plant", "sensor_noise", "state_bound"}) {
    EXPECT_TRUE(j["scenario"].contains(key)) << key;
  }
  EXPECT_EQ(j["arm"]["model"], "two_link");
  EXPECT_FALSE(j.contains("tuning")) << "an absent tuning object stays absent";
}

TEST(ParseConfig, UnknownKeysAreRejectedNamingTheField) {
  EXPECT_THAT(ErrorOf([] { ParseConfig({{"nmae", "x"}}); }), HasSubstr("nmae: unknown key"));
  EXPECT_THAT(ErrorOf([] { ParseConfig({{"scenario", {{"dtt", 1e-4}}}}); }), HasSubstr("scenario.dtt: unknown key"));
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"controller", {{"gains", {{"zeta9", 1.0}}}}}});
              }),
              HasSubstr("controller.gains.zeta9: is not a gain of the time_synchronized law"));
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"arm", {{"link_mas", {1.0, 1.0}}}}});
              }),
              HasSubstr("arm.link_mas: unknown key"));
}

TEST(ParseConfig, BadValuesNameTheFieldAndTheRule) {
  EXPECT_THAT(ErrorOf([] { ParseConfig({{"scenario", {{"dt", 0.0}}}}); }), HasSubstr("scenario.dt = 0.0: must be > 0"));
  EXPECT_THAT(ErrorOf([] { ParseConfig({{"scenario", {{"dt", 3e-4}}}}); }), HasSubstr("must divide the sample period"));
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"controller", {{"law", "fastest"}}}});
              }),
              HasSubstr("controller.law = \"fastest\": must be one of: time_synchronized, elementwise"));
  EXPECT_THAT(ErrorOf([] { ParseConfig({{"metrics", {{"eps_rel", 1.5}}}}); }), HasSubstr("metrics.eps_rel = 1.5"));
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"scenario", {{"initial_state", {{"q", {1.0}}}}}}});
              }),
              HasSubstr("scenario.initial_state.q: must have 2 entries"));
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"scenario", {{"sensor_noise", {{"seed", -3}}}}}});
              }),
              HasSubstr("scenario.sensor_noise.seed = -3: must be >= 0"));
  EXPECT_THAT(ErrorOf([] { ParseConfig(nlohmann::json::array()); }), HasSubstr("config: must be an object"));
}

TEST(ParseConfig, EngineIsScalarOrBatchedAndWrittenBackOnlyWhenGiven) {
  const Config omitted = ParseConfig(nlohmann::json::object());
  EXPECT_EQ(omitted.engine, DefaultSimulationEngine());
  EXPECT_FALSE(ConfigToJson(omitted).contains("engine")) << "a config without it resolves as before";
  const Config scalar = ParseConfig({{"engine", "scalar"}});
  EXPECT_EQ(scalar.engine, SimulationEngine::kScalar);
  EXPECT_EQ(ConfigToJson(scalar)["engine"], "scalar");
  EXPECT_EQ(ParseConfig(ConfigToJson(scalar)).engine, SimulationEngine::kScalar);
  EXPECT_THAT(ErrorOf([] {
                ParseConfig({{"engine", "simd"}});
              }),
              HasSubstr("engine = \"simd\": must be \"scalar\" or \"batched\""));
  if (BatchedEngineUnavailable().empty()) {
    EXPECT_EQ(ParseConfig({{"engine", "batched"}}).engine, SimulationEngine::kBatched);
    EXPECT_EQ(DefaultSimulationEngine(), SimulationEngine::kBatched);
  } else {
    EXPECT_THAT(ErrorOf([] { ParseConfig({{"engine", "batched"}}); }), HasSubstr("engine = \"batched\": must run"));
  }
}

TEST(ApplyOverride, SetsCreatesAndParsesValues) {
  nlohmann::json d = nlohmann::json::object();
  ApplyOverride(&d, "scenario.mode=sampled");  // not JSON: taken as a string
  ApplyOverride(&d, "scenario.dt=0.0005");
  ApplyOverride(&d, "controller.observer=false");
  ApplyOverride(&d, "scenario.torque_limit=[5, 6]");
  EXPECT_EQ(d["scenario"]["mode"], "sampled");
  EXPECT_EQ(d["scenario"]["dt"], 0.0005);
  EXPECT_EQ(d["controller"]["observer"], false);
  EXPECT_EQ(d["scenario"]["torque_limit"], nlohmann::json({5, 6}));
  ApplyOverride(&d, "scenario.dt=0.001");  // the last one wins
  EXPECT_EQ(d["scenario"]["dt"], 0.001);
  const Config c = ParseConfig(d);
  EXPECT_EQ(c.scenario.mode, SimulationMode::kSampled);
  EXPECT_FALSE(c.controller.observer);
}

TEST(ApplyOverride, IndexesArraysInTheDocument) {
  nlohmann::json d = Committed("paper");
  ASSERT_TRUE(d["scenario"]["initial_state"]["q"].is_array());
  ApplyOverride(&d, "scenario.initial_state.q.1=0.25");
  EXPECT_EQ(d["scenario"]["initial_state"]["q"][1], 0.25);
  EXPECT_EQ(ParseConfig(d).scenario.initial_q[1], 0.25);
  EXPECT_THAT(ErrorOf([&] { ApplyOverride(&d, "scenario.initial_state.q.2=0"); }),
              HasSubstr("--set scenario.initial_state.q.2: must index the array of 2 entries with 0..1"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverride(&d, "scenario.initial_state.q.x=0"); }), HasSubstr("must index the array"));
  // An index into a value the file leaves to its default: set it whole.
  nlohmann::json empty = nlohmann::json::object();
  EXPECT_THAT(ErrorOf([&] { ApplyOverride(&empty, "scenario.torque_limit.0=5"); }),
              HasSubstr("scenario.torque_limit is not in the config (its default applies)"));
}

TEST(ApplyOverride, MalformedAssignmentsAreErrors) {
  nlohmann::json d = {{"name", "x"}};
  for (const std::string bad : {"scenario.dt", "=5", ""}) {
    EXPECT_THAT(ErrorOf([&] { ApplyOverride(&d, bad); }), HasSubstr("must have the form dotted.path=value")) << bad;
  }
  EXPECT_THAT(ErrorOf([&] { ApplyOverride(&d, "name.first=1"); }),
              HasSubstr("--set name.first: name is not an object"));
  EXPECT_EQ(d, nlohmann::json({{"name", "x"}})) << "these fail before anything is written";
  EXPECT_THAT(ErrorOf([&] { ApplyOverride(&d, "scenario..dt=1"); }), HasSubstr("empty name in the path"));
}

TEST(ApplyGainsFile, ReplacesTheLawAndTheNamedGainsOnly) {
  nlohmann::json d = Committed("paper");
  ApplyGainsFile(&d, {{"controller", "elementwise"}, {"gains", {{"zeta2", 5.0}, {"beta", 0.8}}}}, "g.json");
  const Config c = ParseConfig(d);
  EXPECT_EQ(c.controller.law(), ControlLaw::kElementwise);
  EXPECT_EQ(c.controller.gains["zeta2"], 5.0);
  EXPECT_EQ(c.controller.gains["beta"], 0.8);
  EXPECT_EQ(c.controller.gains["zeta1"], Gains{}["zeta1"]);
  // Into a document with no controller object at all.
  nlohmann::json empty = nlohmann::json::object();
  ApplyGainsFile(&empty, {{"gains", {{"xi", 0.02}}}}, "g.json");
  EXPECT_EQ(ParseConfig(empty).controller.gains["xi"], 0.02);
  EXPECT_EQ(ParseConfig(empty).controller.law(), ControlLaw::kTimeSynchronized);
}

TEST(ApplyGainsFile, ErrorsNameTheFile) {
  nlohmann::json d = nlohmann::json::object();
  EXPECT_THAT(ErrorOf([&] {
                ApplyGainsFile(&d, {{"controller", "elementwise"}}, "g.json");
              }),
              HasSubstr("g.json: gains: is required"));
  EXPECT_THAT(ErrorOf([&] {
                ApplyGainsFile(&d, {{"controller", "bang_bang"}, {"gains", nlohmann::json::object()}}, "g.json");
              }),
              HasSubstr("g.json: controller = \"bang_bang\": must be one of"));
  EXPECT_THAT(ErrorOf([&] {
                ApplyGainsFile(&d, {{"gains", {{"zeta1", -1.0}}}}, "g.json");
              }),
              HasSubstr("g.json: gains.zeta1"));
  EXPECT_THAT(ErrorOf([&] {
                ApplyGainsFile(&d, {{"gains", {{"zeta0", 1.0}}}}, "g.json");
              }),
              HasSubstr("g.json: gains.zeta0: is not a gain of the elementwise law"));
  EXPECT_THAT(ErrorOf([&] { ApplyGainsFile(&d, nlohmann::json::array(), "g.json"); }),
              HasSubstr("g.json: must be a JSON object"));
}

TEST(LoadConfig, AppliesGainsFileThenOverridesInOrder) {
  const Config c = LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper.json", TSTUNE_SOURCE_DIR "/configs/gains/paper.json",
                              {"controller.gains.zeta2=6", "controller.gains.zeta2=7"}, nullptr);
  EXPECT_EQ(c.controller.gains["zeta2"], 7.0);
  nlohmann::json resolved;
  LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper.json", "", {}, &resolved);
  EXPECT_EQ(resolved, ConfigToJson(ParseConfig(Committed("paper"))));
  EXPECT_THAT(ErrorOf([] { LoadConfig("/nonexistent/c.json", "", {}, nullptr); }),
              HasSubstr("/nonexistent/c.json: cannot read file"));
}

}  // namespace
}  // namespace tstune
