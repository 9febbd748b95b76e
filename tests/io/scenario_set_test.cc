// Scenario sets (src/io/scenario_set.h): the base alone, an explicit list of variations,
// and the seeded generator: reproducible for a seed, inside its ranges, count limits, and
// errors that name the variation's field.
#include "io/scenario_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/scenario_json.h"
#include "tstune/errors.h"

namespace tstune {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const nlohmann::json& set) {
  try {
    BuildScenarioSet(set, Scenario::Paper(), ArmShape::OfJoints(2));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::vector<Scenario> Build(const nlohmann::json& set, const Scenario& base = Scenario::Paper()) {
  return BuildScenarioSet(set, base, ArmShape::OfJoints(2));
}

Scenario SampledPaper() {
  Scenario s = Scenario::Paper();
  s.mode = SimulationMode::kSampled;  // sensor noise needs the sampled loop
  return s;
}

nlohmann::json Generate(nlohmann::json generate) { return {{"generate", std::move(generate)}}; }

TEST(ScenarioSet, NullIsTheBaseAlone) {
  const std::vector<Scenario> set = Build(nullptr);
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(ScenarioToJson(set[0]), ScenarioToJson(Scenario::Paper()));
}

TEST(ScenarioSet, ListPatchesTheBaseAndNamesItsEntries) {
  const std::vector<Scenario> set =
      Build({{"list", {{{"name", "heavy"}, {"plant", {{"payload_mass", 0.4}}}}, {{"duration", 5.0}}}}});
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[0].name, "heavy");
  EXPECT_EQ(set[0].plant.payload_mass, 0.4);
  EXPECT_EQ(set[0].duration, Scenario::Paper().duration) << "the rest is the base's";
  EXPECT_EQ(set[1].name, "paper-1") << "an unnamed entry: base name and index";
  EXPECT_EQ(set[1].duration, 5.0);
  EXPECT_EQ(set[1].plant.payload_mass, 0.0);
}

TEST(ScenarioSet, ListErrorsNameTheEntry) {
  EXPECT_THAT(ErrorOf({{"list", {{{"duration", 5.0}}, {{"dt", -1.0}}}}}),
              HasSubstr("scenario_set.list.1.dt = -1.0: must be > 0"));
  EXPECT_THAT(ErrorOf({{"list", {{{"dtt", 1.0}}}}}), HasSubstr("scenario_set.list.0.dtt: unknown key"));
  EXPECT_THAT(ErrorOf({{"list", nlohmann::json::array()}}), HasSubstr("scenario_set.list: must be a non-empty array"));
  EXPECT_THAT(ErrorOf({{"list", {3}}}), HasSubstr("scenario_set.list.0: must be an object"));
}

TEST(ScenarioSet, ExactlyOneOfListAndGenerate) {
  EXPECT_THAT(ErrorOf(nlohmann::json::object()), HasSubstr("must have exactly one of \"list\" or \"generate\""));
  EXPECT_THAT(ErrorOf({{"list", {nlohmann::json::object()}}, {"generate", nlohmann::json::object()}}),
              HasSubstr("exactly one of"));
  EXPECT_THAT(ErrorOf({{"list", {nlohmann::json::object()}}, {"lists", 1}}),
              HasSubstr("scenario_set.lists: unknown key"));
}

TEST(ScenarioSet, GenerateDrawsInsideItsRanges) {
  const std::vector<Scenario> set = Build(Generate({{"count", 20},
                                                    {"seed", 7},
                                                    {"initial_q", {{"min", {0.8, -0.2}}, {"max", {1.2, 0.2}}}},
                                                    {"payload_mass", {{"min", 0.0}, {"max", 0.5}}},
                                                    {"inertia_scale", {{"min", 0.9}, {"max", 1.1}}},
                                                    {"fault_onset_shift", {{"min", -2.0}, {"max", 2.0}}},
                                                    {"fault_severity_scale", {{"min", 0.8}, {"max", 1.2}}},
                                                    {"sensor_noise", {{"position_std", 1e-5}}}}),
                                          SampledPaper());
  ASSERT_EQ(set.size(), 20u);
  const Scenario base = SampledPaper();
  bool some_differ = false;
  for (size_t k = 0; k < set.size(); ++k) {
    const Scenario& s = set[k];
    EXPECT_EQ(s.name, "paper-" + std::to_string(k));
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(s.initial_q[i], i == 0 ? 0.8 : -0.2);
      EXPECT_LE(s.initial_q[i], i == 0 ? 1.2 : 0.2);
    }
    EXPECT_GE(s.plant.payload_mass, 0.0);
    EXPECT_LE(s.plant.payload_mass, 0.5);
    EXPECT_GE(s.plant.inertia_scale, 0.9);
    EXPECT_LE(s.plant.inertia_scale, 1.1);
    ASSERT_EQ(s.faults.faults().size(), base.faults.faults().size());
    for (size_t f = 0; f < s.faults.faults().size(); ++f) {
      const ActuatorFault& a = s.faults.faults()[f];
      const ActuatorFault& b = base.faults.faults()[f];
      EXPECT_EQ(a.joint, b.joint);
      EXPECT_LE(std::abs(a.onset - b.onset), 2.0 + 1e-12);
      const double lost = 1.0 - b.effectiveness;
      EXPECT_GE(1.0 - a.effectiveness, 0.8 * lost - 1e-12);
      EXPECT_LE(1.0 - a.effectiveness, 1.2 * lost + 1e-12);
    }
    EXPECT_EQ(s.noise.position_std, 1e-5);
    EXPECT_EQ(s.noise.velocity_std, 0.0);
    EXPECT_EQ(s.duration, base.duration) << "what the generator does not draw is the base's";
    some_differ |= s.initial_q != set[0].initial_q;
  }
  EXPECT_TRUE(some_differ);
  EXPECT_THAT(
      ErrorOf(Generate({{"sensor_noise", {{"position_std", 1e-5}}}})),
      HasSubstr("scenario_set.generate.sensor_noise.position_std = 1e-05: must be 0 unless scenario.mode = sampled"));
  EXPECT_NE(set[0].noise.seed, set[1].noise.seed) << "each scenario its own noise stream";
}

TEST(ScenarioSet, GenerateIsReproducibleForASeed) {
  const nlohmann::json g = {{"count", 5},
                            {"payload_mass", {{"min", 0.0}, {"max", 0.5}}},
                            {"initial_q", {{"min", {0.5, -1.0}}, {"max", {1.5, 1.0}}}}};
  nlohmann::json seven = g, eight = g;
  seven["seed"] = 7;
  eight["seed"] = 8;
  const std::vector<Scenario> a = Build(Generate(seven)), b = Build(Generate(seven)), c = Build(Generate(eight));
  ASSERT_EQ(a.size(), 5u);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(ScenarioToJson(a[k]), ScenarioToJson(b[k])) << k;
  EXPECT_NE(ScenarioToJson(a[0]), ScenarioToJson(c[0])) << "another seed, other scenarios";
  // A larger count extends the same sequence.
  nlohmann::json more = seven;
  more["count"] = 6;
  const std::vector<Scenario> d = Build(Generate(more));
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(ScenarioToJson(a[k]), ScenarioToJson(d[k])) << k;
}

TEST(ScenarioSet, GenerateDefaultsAndIncludeBase) {
  EXPECT_EQ(Build(Generate(nlohmann::json::object())).size(), 16u) << "count defaults to 16";
  const std::vector<Scenario> set = Build(Generate({{"count", 2}, {"include_base", true}}));
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(ScenarioToJson(set[0]), ScenarioToJson(Scenario::Paper()));
  EXPECT_EQ(set[1].initial_q, Scenario::Paper().initial_q) << "no initial_q box: the base's q";
}

TEST(ScenarioSet, GenerateCountLimitsAndBadRanges) {
  EXPECT_THAT(ErrorOf(Generate({{"count", 0}})),
              HasSubstr("scenario_set.generate.count = 0: must satisfy 1 <= count <= 10000"));
  EXPECT_THAT(ErrorOf(Generate({{"count", 10001}})), HasSubstr("scenario_set.generate.count = 10001"));
  EXPECT_THAT(ErrorOf(Generate({{"count", 2.5}})), HasSubstr("scenario_set.generate.count: must be an integer"));
  EXPECT_THAT(ErrorOf(Generate({{"seed", -1}})), HasSubstr("scenario_set.generate.seed = -1: must be >= 0"));
  EXPECT_EQ(Build(Generate({{"count", 1}})).size(), 1u);
  EXPECT_THAT(ErrorOf(Generate({{"payload_mass", {{"min", 0.5}, {"max", 0.1}}}})),
              HasSubstr("scenario_set.generate.payload_mass.max = 0.1: must be >= min 0.5"));
  EXPECT_THAT(ErrorOf(Generate({{"payload_mass", {{"min", 0.5}}}})),
              HasSubstr("scenario_set.generate.payload_mass.max: is required"));
  EXPECT_THAT(ErrorOf(Generate({{"initial_q", {{"min", {1.0, 0.0}}, {"max", {0.5, 0.0}}}}})),
              HasSubstr("scenario_set.generate.initial_q.max.0 = 0.5: must be >= min 1.0"));
  EXPECT_THAT(ErrorOf(Generate({{"initial_q", {{"min", {1.0}}}}})),
              HasSubstr("scenario_set.generate.initial_q.min: must have 2 entries"));
  EXPECT_THAT(ErrorOf(Generate({{"cnt", 3}})), HasSubstr("scenario_set.generate.cnt: unknown key"));
  // A drawn value the scenario rules reject is reported as the generator's.
  EXPECT_THAT(ErrorOf(Generate({{"payload_mass", {{"min", -1.0}, {"max", -0.5}}}})),
              HasSubstr("scenario_set.generate"));
}

}  // namespace
}  // namespace tstune
