// Jobs in groups of one case (GroupJobs) and the batched engine behind the dispatcher:
// every job in exactly one group, a group's jobs of one case and in order, no more of them
// than the case's capacity and evenly sized; and each job's metrics the same bits as the
// scalar engine's, whatever the thread count and whatever shares its group.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tstune/io/config.h"
#include "tstune/io/serialization.h"
#include "tstune/parallel/job_dispatcher.h"

namespace tstune {
namespace {

Config Robust() {
  return LoadConfig(TSTUNE_SOURCE_DIR "/configs/robust.json", "",
                    {"scenario_set.generate.count=3", "scenario.duration=2"}, nullptr);
}

// The config's gains and `count - 1` others, each gain scaled by up to a factor 2.
std::vector<Gains> GainSets(const Gains& base, int count, unsigned seed) {
  std::vector<Gains> out{base};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> factor(0.5, 2.0);
  while (static_cast<int>(out.size()) < count) {
    Gains g = base;
    for (const char* name : {"zeta1", "zeta2", "varrho1", "varrho2", "gamma4"}) g[name] *= factor(rng);
    std::string error;
    if (ValidateGains(g, &error)) out.push_back(g);
  }
  return out;
}

std::vector<SimulationCase> CasesOn(const Config& c, SimulationEngine engine) {
  return MakeCases(c.arm, c.controller, c.scenarios, c.metrics, engine);
}

TEST(GroupJobs, EveryJobOnceInGroupsOfOneCaseWithinItsCapacity) {
  if (!BatchedEngineUnavailable().empty()) GTEST_SKIP() << BatchedEngineUnavailable();
  const Config c = Robust();
  std::vector<SimulationCase> cases = CasesOn(c, SimulationEngine::kBatched);                    // 0..2: lanes
  for (SimulationCase& scalar : CasesOn(c, SimulationEngine::kScalar)) cases.push_back(scalar);  // 3..5: one by one
  ASSERT_EQ(GroupCapacity(cases[0]), kMaxLanesPerGroup);
  ASSERT_EQ(GroupCapacity(cases[3]), 1);
  std::mt19937 rng(4);
  for (long count : {1L, 5L, 40L, 150L}) {
    std::vector<SimulationJob> jobs;
    for (long j = 0; j < count; ++j) jobs.push_back({static_cast<int>(rng() % cases.size()), c.controller.gains});
    for (int workers : {1, 2, 3, 8}) {
      const std::vector<JobGroup> groups = GroupJobs(jobs, cases, workers);
      std::vector<int> seen(count, 0);
      std::vector<std::vector<long>> sizes(cases.size());
      for (const JobGroup& g : groups) {
        ASSERT_FALSE(g.jobs.empty());
        EXPECT_LE(static_cast<int>(g.jobs.size()), GroupCapacity(cases[g.case_index]));
        EXPECT_TRUE(std::is_sorted(g.jobs.begin(), g.jobs.end()));
        for (long j : g.jobs) {
          EXPECT_EQ(jobs[j].case_index, g.case_index);
          ++seen[j];
        }
        sizes[g.case_index].push_back(static_cast<long>(g.jobs.size()));
      }
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), count) << "every job in exactly one group";
      for (const std::vector<long>& s : sizes) {
        if (s.empty()) continue;
        EXPECT_LE(*std::max_element(s.begin(), s.end()) - *std::min_element(s.begin(), s.end()), 1) << "evenly";
      }
    }
  }
  // One case's 24 jobs for two workers: two groups of 12, one for each.
  const std::vector<SimulationJob> one(24, SimulationJob{0, c.controller.gains});
  const std::vector<JobGroup> two = GroupJobs(one, cases, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].jobs.size(), 12u);
}

TEST(BatchedEngine, GivesTheScalarEnginesMetricsBitForBitOnAnyThreadCount) {
  if (!BatchedEngineUnavailable().empty()) GTEST_SKIP() << BatchedEngineUnavailable();
  const Config c = Robust();
  const std::vector<SimulationCase> scalar = CasesOn(c, SimulationEngine::kScalar);
  const std::vector<SimulationCase> batched = CasesOn(c, SimulationEngine::kBatched);
  for (const SimulationCase& k : batched) ASSERT_EQ(LaneCoverageGap(k), "");
  std::vector<SimulationJob> jobs;
  for (const Gains& g : GainSets(c.controller.gains, 7, 11)) {
    for (int s = 0; s < static_cast<int>(scalar.size()); ++s) jobs.push_back({s, g});
  }
  std::vector<std::string> expected;
  for (const Metrics& m : ThreadDispatcher(1).Run(jobs, scalar)) expected.push_back(MetricsToJson(m).dump());
  EXPECT_NE(expected[0], expected[3]) << "the gains must matter for this test";
  std::vector<SimulationJob> reversed(jobs.rbegin(), jobs.rend());  // other groups, other lanes
  for (int threads : {1, 2, 3}) {
    const std::vector<Metrics> got = ThreadDispatcher(threads).Run(jobs, batched);
    const std::vector<Metrics> back = ThreadDispatcher(threads).Run(reversed, batched);
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      EXPECT_EQ(MetricsToJson(got[j]).dump(), expected[j]) << "job " << j << ", " << threads << " threads";
      EXPECT_EQ(MetricsToJson(back[jobs.size() - 1 - j]).dump(), expected[j]) << "job " << j << " reversed";
    }
  }
}

TEST(BatchedEngine, RunsWhatItDoesNotCoverOnTheScalarCodeAndSaysWhy) {
  const Config planar = LoadConfig(TSTUNE_SOURCE_DIR "/configs/planar3.json", "", {"scenario.duration=1"}, nullptr);
  const SimulationCase chain = CasesOn(planar, SimulationEngine::kBatched).front();
  EXPECT_EQ(LaneCoverageGap(chain), "the arm is not the closed-form two-link arm");
  EXPECT_EQ(GroupCapacity(chain), 1);
  const Config pd =
      LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper-sampled.json", "",
                 {"scenario.duration=1", "controller.law=computed_torque_pid", "controller.gains={}"}, nullptr);
  const SimulationCase other_law = CasesOn(pd, SimulationEngine::kBatched).front();
  EXPECT_EQ(LaneCoverageGap(other_law), "the law is neither time_synchronized nor elementwise");
  EXPECT_EQ(LaneCoverageGap(CasesOn(pd, SimulationEngine::kScalar).front()), "the scalar engine is chosen");
  for (const SimulationCase* k : {&chain, &other_law}) {
    const Gains& g = k->controller.gains;
    EXPECT_EQ(MetricsToJson(RunCaseGroup(*k, {g}).front()).dump(), MetricsToJson(RunCase(*k, g)).dump());
  }
}

}  // namespace
}  // namespace tstune
