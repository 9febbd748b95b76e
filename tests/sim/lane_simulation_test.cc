// K runs of one scenario at once (sim/lane_simulation.h) against the scalar engine: every
// recorded value of every lane the same bits as Simulate's with the lane's gains, the same
// status and metrics, on the paper's sampled setting and on robust.json's scenarios
// (noise, payloads, shifted faults), for the paper's law with and without the observer
// and for the element-wise law; a lane's trajectory the same to the bit whatever else
// shares its batch.
#include "sim/lane_simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "tstune/io/config.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulator.h"

namespace tstune {
namespace {

const std::string kConfigs = TSTUNE_SOURCE_DIR "/configs/";

// The config's gains and `count - 1` admissible sets around them (each gain scaled by up
// to a factor 2, the powers and xi kept inside their ranges).
std::vector<Gains> GainSets(const Gains& base, int count, unsigned seed) {
  std::vector<Gains> out{base};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> factor(0.5, 2.0), power(0.55, 0.95), above(1.05, 1.6);
  while (static_cast<int>(out.size()) < count) {
    Gains g = base;
    for (const char* name : {"zeta1", "zeta2", "varrho1", "varrho2", "gamma4", "gamma2"}) g[name] *= factor(rng);
    g["p1"] = power(rng), g["p2"] = power(rng), g["g1"] = above(rng), g["g2"] = above(rng);
    g["xi"] = 0.01 * factor(rng);
    std::string error;
    if (ValidateGains(g, &error)) out.push_back(g);
  }
  return out;
}

// The lanes against Simulate, lane by lane: the same bits in every recorded value, the
// same status at the same time, and so the same metrics. Both engines compute sin, cos,
// exp and log with the same vector code (tstune/model/lane_math.h) and every other
// operation in the same order, unfused; anything less would not do, since a run whose
// torque chatters amplifies one ULP to 1e-3 within seconds (docs/performance.md, "One
// arithmetic for both engines").
void ExpectLanesMatchTheScalarEngine(const Config& c, const Scenario& scenario, const std::vector<Gains>& gains,
                                     bool observer) {
  const auto& arm = static_cast<const TwoLinkArm&>(*c.arm);
  EXPECT_EQ(LaneSimulationGap(arm, gains.front().law(), scenario), "");
  const std::vector<Trajectory> lanes = SimulateLanes(arm, gains, observer, scenario);
  ASSERT_EQ(lanes.size(), gains.size());
  for (size_t l = 0; l < gains.size(); ++l) {
    const Trajectory want = Simulate(c.arm, ControllerSettings{gains[l], observer}, scenario);
    const Trajectory& got = lanes[l];
    EXPECT_EQ(got.status, want.status) << "lane " << l;
    ASSERT_EQ(got.size(), want.size()) << "lane " << l;
    if (want.status != SimulationStatus::kCompleted) EXPECT_EQ(got.failure_time, want.failure_time) << "lane " << l;
    const long n = want.size();
    EXPECT_EQ(got.time.head(n), want.time.head(n));
    int member_index = 0;
    for (const auto member : {&Trajectory::q, &Trajectory::qd, &Trajectory::q_ref, &Trajectory::e, &Trajectory::tau,
                              &Trajectory::d, &Trajectory::d_hat, &Trajectory::s}) {
      const Eigen::MatrixXd a = (got.*member).leftCols(n), b = (want.*member).leftCols(n);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0)
          << "lane " << l << ", recorded array " << member_index << ": largest difference "
          << (a - b).cwiseAbs().maxCoeff();
      ++member_index;
    }
    const MetricOptions options = c.metrics.ForScenario(scenario);
    const Metrics x = Evaluate(got, options), y = Evaluate(want, options);
    EXPECT_EQ(x.TotalIae(), y.TotalIae()) << "lane " << l;
    EXPECT_EQ(x.torque_effort, y.torque_effort) << "lane " << l;
    EXPECT_EQ(x.sync_spread, y.sync_spread) << "lane " << l;
    EXPECT_EQ(std::isnan(x.post_fault_max_error), std::isnan(y.post_fault_max_error)) << "lane " << l;
    if (!std::isnan(y.post_fault_max_error)) EXPECT_EQ(x.post_fault_max_error, y.post_fault_max_error) << "lane " << l;
  }
}

TEST(LaneSimulation, PaperSampledMatchesTheScalarEngineForEveryLaw) {
  const Config c = LoadConfig(kConfigs + "paper-sampled.json", "", {}, nullptr);
  const std::vector<Gains> ts = GainSets(c.controller.gains, 5, 3);
  ExpectLanesMatchTheScalarEngine(c, c.scenario, ts, true);
  ExpectLanesMatchTheScalarEngine(c, c.scenario, ts, false);
  std::vector<Gains> elementwise;
  for (const Gains& g : ts) {
    Gains e(ControlLaw::kElementwise);
    for (int i = 0; i < e.size(); ++i) e.value(i) = g.value(i);
    elementwise.push_back(e);
  }
  ExpectLanesMatchTheScalarEngine(c, c.scenario, elementwise, true);
}

TEST(LaneSimulation, RobustScenariosMatchTheScalarEngine) {
  // Noise, payloads, inertia scales, shifted faults; 6 s of each, 3 of the 16.
  const Config c = LoadConfig(kConfigs + "robust.json", "", {"scenario.duration=6"}, nullptr);
  const std::vector<Gains> gains = GainSets(c.controller.gains, 3, 5);
  for (int s : {0, 5, 11}) ExpectLanesMatchTheScalarEngine(c, c.scenarios[s], gains, true);
}

TEST(LaneSimulation, ALaneIsTheSameWhateverSharesItsBatch) {
  const Config c = LoadConfig(kConfigs + "paper-sampled.json", "", {"scenario.duration=3"}, nullptr);
  const auto& arm = static_cast<const TwoLinkArm&>(*c.arm);
  const std::vector<Gains> gains = GainSets(c.controller.gains, 11, 9);  // one full vector and a remainder
  const std::vector<Trajectory> all = SimulateLanes(arm, gains, true, c.scenario);
  std::vector<Gains> reversed(gains.rbegin(), gains.rend());
  const std::vector<Trajectory> back = SimulateLanes(arm, reversed, true, c.scenario);
  for (size_t l = 0; l < gains.size(); ++l) {
    const Trajectory one = SimulateLanes(arm, {gains[l]}, true, c.scenario).front();
    for (const Trajectory* other : {&all[l], &back[gains.size() - 1 - l]}) {
      ASSERT_EQ(one.size(), other->size());
      EXPECT_EQ(one.q, other->q) << "lane " << l;
      EXPECT_EQ(one.tau, other->tau) << "lane " << l;
      EXPECT_EQ(one.d_hat, other->d_hat) << "lane " << l;
    }
  }
}

TEST(LaneSimulation, ADivergingLaneStopsWithItsStatusAndTheOthersGoOn) {
  // A state bound that some of the gain sets cross and others do not: from q(0) = (0.2, 0)
  // the reference takes q1 to 0.6396 rad, which the gentler of these gain sets stay below.
  Config c = LoadConfig(kConfigs + "paper-sampled.json", "",
                        {"scenario.duration=3", "scenario.initial_state.q=[0.2,0]"}, nullptr);
  c.scenario.state_bound = 0.636;
  const std::vector<Gains> gains = GainSets(c.controller.gains, 8, 21);
  int failed = 0;
  for (const Gains& g : gains) {
    failed += Simulate(c.arm, ControllerSettings{g, true}, c.scenario).status != SimulationStatus::kCompleted;
  }
  ASSERT_GT(failed, 0) << "no lane crosses the bound: the test needs another bound";
  ASSERT_LT(failed, 8) << "every lane crosses the bound: the test needs another bound";
  ExpectLanesMatchTheScalarEngine(c, c.scenario, gains, true);
}

}  // namespace
}  // namespace tstune
