// Every bundled config, run with its own gains on its base scenario, completes and brings
// every joint into its convergence band before the first fault: a bundled example never
// fails its own metric (planar3 once left joint 3 outside its band, so that its spread
// was infinite).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tstune/io/config.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulator.h"

namespace tstune {
namespace {

std::vector<std::string> BundledConfigs() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(TSTUNE_SOURCE_DIR "/configs")) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(BundledConfigs, OwnGainsBringEveryJointIntoItsBand) {
  const std::vector<std::string> paths = BundledConfigs();
  ASSERT_GE(paths.size(), 7u);  // paper, paper-sampled, planar3, robust, template, ur5, ur5-robust
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const Config config = LoadConfig(path, "", {}, nullptr);
    const Metrics m = Evaluate(Simulate(config.arm, config.controller, config.scenario), config.metrics);
    ASSERT_EQ(m.status, SimulationStatus::kCompleted);
    for (Eigen::Index i = 0; i < m.convergence_time.size(); ++i) {
      EXPECT_TRUE(std::isfinite(m.convergence_time[i])) << "joint " << i + 1 << " never enters its band";
    }
    EXPECT_TRUE(std::isfinite(m.sync_spread));
  }
}

}  // namespace
}  // namespace tstune
