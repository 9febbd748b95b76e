// A serial chain at K states in one pass (model/chain_lanes.h): every lane within a few
// ULP of ChainArm's recursions, on the bundled arms (the UR5 with its armature) and on
// generated chains of 1, 7 and 16 joints with prismatic joints; a lane's bits independent
// of its batch; the same bits on every SIMD target with FMA this CPU runs.
#include "model/chain_lanes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "support/generated_chain.h"
#include "support/simd_targets.h"
#include "support/temp_dir.h"
#include "tstune/model/chain_arm.h"
#include "tstune/model/urdf_chain.h"

namespace tstune {
namespace {

const std::string kUrdfDir = TSTUNE_SOURCE_DIR "/configs/urdf/";

struct Named {
  std::string name;
  SerialChain chain;
};

std::vector<Named> Chains() {
  std::vector<Named> out;
  SerialChain two = LoadUrdfChain(kUrdfDir + "two_link.urdf", "base_link", "tip");
  two.gravity = {0.0, -9.81, 0.0};
  SerialChain planar = LoadUrdfChain(kUrdfDir + "planar3.urdf", "base_link", "tip");
  planar.gravity = {0.0, -9.81, 0.0};
  SerialChain ur5 = LoadUrdfChain(kUrdfDir + "ur5.urdf", "base_link", "tool0");
  for (int i = 0; i < 6; ++i) ur5.joints[i].armature = 0.1 * (i + 1);
  out.push_back({"two_link", two});
  out.push_back({"planar3", planar});
  out.push_back({"ur5 with armature", ur5});
  for (int n : {1, 7, kMaxChainJoints}) {
    const test::TempDir dir;
    const std::string path = dir / "generated.urdf";
    std::ofstream(path) << test::GeneratedChain(n);
    SerialChain generated = LoadUrdfChain(path, "l0", "l" + std::to_string(n));
    generated.gravity = {0.3, -1.0, -9.7};
    out.push_back({"generated " + std::to_string(n), generated});
  }
  return out;
}

struct Batch {
  Batch(int joints, size_t k) : n(joints), lanes(k), q(n * k), qd(n * k), mass(n * n * k), cqd(n * k), gravity(n * k) {}
  int n;
  size_t lanes;
  std::vector<double> q, qd, mass, cqd, gravity;
  void Run(const ChainConstants& c) {
    ChainDynamicsLanes(c, lanes, q.data(), qd.data(), mass.data(), cqd.data(), gravity.data());
  }
  std::vector<double> Lane(size_t i) const {  // lane i's outputs, in one order
    std::vector<double> out;
    for (int e = 0; e < n * n; ++e) out.push_back(mass[e * lanes + i]);
    for (int j = 0; j < n; ++j) out.push_back(cqd[j * lanes + i]);
    for (int j = 0; j < n; ++j) out.push_back(gravity[j * lanes + i]);
    return out;
  }
};

Batch RandomBatch(int n, size_t k, unsigned seed) {
  Batch b(n, k);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-3.5, 3.5), rate(-3.0, 3.0);
  for (double& v : b.q) v = angle(rng);
  for (double& v : b.qd) v = rate(rng);
  return b;
}

TEST(ChainLanes, EveryLaneAgreesWithChainArm) {
  for (const Named& c : Chains()) {
    SCOPED_TRACE(c.name);
    const ChainArm arm(c.chain, {});
    const ChainConstants constants = MakeChainConstants(c.chain);
    const int n = c.chain.dof();
    for (size_t k : {1, 8, 13}) {
      Batch b = RandomBatch(n, k, 3 + static_cast<unsigned>(k) + static_cast<unsigned>(n));
      b.Run(constants);
      DynamicsTerms t(n);
      double worst = 0.0;
      for (size_t i = 0; i < k; ++i) {
        Eigen::VectorXd q(n), qd(n);
        for (int j = 0; j < n; ++j) q[j] = b.q[j * k + i], qd[j] = b.qd[j * k + i];
        arm.ComputeDynamics(q, qd, &t);
        std::vector<double> want;
        for (int r = 0; r < n; ++r) {
          for (int col = 0; col < n; ++col) want.push_back(t.mass(r, col));
        }
        for (int j = 0; j < n; ++j) want.push_back(t.coriolis_times_qd[j]);
        for (int j = 0; j < n; ++j) want.push_back(t.gravity[j]);
        const std::vector<double> got = b.Lane(i);
        // Against the entries' scale (the largest of each kind): an off-diagonal entry
        // that cancels to near zero carries the absolute error of the terms it sums.
        const double scale = std::max(1.0, t.mass.cwiseAbs().maxCoeff() + t.coriolis_times_qd.cwiseAbs().maxCoeff() +
                                               t.gravity.cwiseAbs().maxCoeff());
        for (size_t e = 0; e < got.size(); ++e) {
          const double error = std::abs(got[e] - want[e]) / scale;
          worst = std::max(worst, error);
          // Not yet the same bits: Eigen's products in ChainArm sum in another order than
          // these lanes do (issue 26, before chain arms join the batched engine).
          ASSERT_LT(error, 1e-13) << "lane " << i << " of " << k << ", entry " << e << ": " << got[e] << " against "
                                  << want[e];
        }
      }
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", worst);
      RecordProperty("worst_" + std::to_string(n) + "_joints_" + std::to_string(k) + "_lanes", text);
    }
  }
}

TEST(ChainLanes, ALaneDependsOnItsOwnStateOnly) {
  const SerialChain ur5 = LoadUrdfChain(kUrdfDir + "ur5.urdf", "base_link", "tool0");
  const ChainConstants constants = MakeChainConstants(ur5);
  Batch all = RandomBatch(6, 13, 17);
  all.Run(constants);
  for (size_t i = 0; i < 13; ++i) {
    Batch one(6, 1);
    for (int j = 0; j < 6; ++j) one.q[j] = all.q[j * 13 + i], one.qd[j] = all.qd[j * 13 + i];
    one.Run(constants);
    const std::vector<double> a = one.Lane(0), b = all.Lane(i);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "lane " << i;
  }
}

TEST(ChainLanes, TheSameBitsOnEveryTargetWithFma) {
  for (const Named& c : Chains()) {
    SCOPED_TRACE(c.name);
    const ChainConstants constants = MakeChainConstants(c.chain);
    test::ExpectTheSameBitsOnEveryTargetWithFma([&] {
      Batch b = RandomBatch(c.chain.dof(), 13, 29);
      b.Run(constants);
      std::vector<double> all = b.mass;
      all.insert(all.end(), b.cqd.begin(), b.cqd.end());
      all.insert(all.end(), b.gravity.begin(), b.gravity.end());
      return all;
    });
  }
}

}  // namespace
}  // namespace tstune
