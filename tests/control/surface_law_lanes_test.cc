// The paper's law and its element-wise contrast for K gain sets at once
// (control/surface_law_lanes.h): every lane within a few ULP of SurfaceLaw::Compute with
// its own gains (the same bits for two joints), on both sides of the xi-ball, at e = 0 and
// s = 0, for 2, 3 and 6 joints;
// a lane's bits independent of its batch; the same bits on every SIMD target with FMA.
#include "control/surface_law_lanes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "support/simd_targets.h"
#include "tstune/control/surface_law.h"

namespace tstune {
namespace {

// K lanes of gains and states, and the outputs.
struct Batch {
  Batch(int joints, size_t k)
      : n(joints),
        lanes(k),
        gain(11, std::vector<double>(k)),
        e(n * k),
        ed(n * k),
        qdd(n * k),
        sw(n * k),
        rate(n * k),
        v(n * k),
        s(n * k) {}
  int n;
  size_t lanes;
  std::vector<std::vector<double>> gain;  // zeta1 varrho1 p1 g1 zeta2 varrho2 p2 g2 xi k1 k2
  std::vector<double> e, ed, qdd, sw, rate, v, s;

  SurfaceGains GainsOf(size_t i) const {
    SurfaceGains g;
    g.zeta1 = gain[0][i], g.varrho1 = gain[1][i], g.p1 = gain[2][i], g.g1 = gain[3][i];
    g.zeta2 = gain[4][i], g.varrho2 = gain[5][i], g.p2 = gain[6][i], g.g2 = gain[7][i];
    g.xi = gain[8][i];
    return g;
  }
  void Run(bool time_synchronized) {
    const SurfaceGainLanes g{gain[0].data(), gain[1].data(), gain[2].data(), gain[3].data(),
                             gain[4].data(), gain[5].data(), gain[6].data(), gain[7].data(),
                             gain[8].data(), gain[9].data(), gain[10].data()};
    SurfaceLawLanes(time_synchronized, g, n, lanes, e.data(), ed.data(), qdd.data(), sw.data(), rate.data(), v.data(),
                    s.data());
  }
  std::vector<double> Lane(size_t i) const {
    std::vector<double> out;
    for (const std::vector<double>* x : {&sw, &rate, &v, &s}) {
      for (int j = 0; j < n; ++j) out.push_back((*x)[j * lanes + i]);
    }
    return out;
  }
};

// Gains from the admissible set, states spread over decades of |e| so that lanes fall on
// both sides of the xi-ball; every fifth lane e = 0, every seventh s = 0 (ed = -s_w(e) is
// not known beforehand, so e = 0 and ed = 0 there).
Batch RandomBatch(int n, size_t k, unsigned seed) {
  Batch b(n, k);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), sign(-1.0, 1.0);
  for (size_t i = 0; i < k; ++i) {
    SurfaceGains g;
    g.zeta1 = 0.2 + 5.0 * u(rng), g.varrho1 = 0.01 + u(rng), g.p1 = 0.51 + 0.48 * u(rng), g.g1 = 1.01 + u(rng);
    g.zeta2 = 0.5 + 10.0 * u(rng), g.varrho2 = 0.01 + u(rng), g.p2 = 0.51 + 0.48 * u(rng), g.g2 = 1.01 + u(rng);
    g.xi = 0.001 + 0.05 * u(rng);
    const SwitchingCoefficients c = ComputeSwitchingCoefficients(g);
    const double values[] = {g.zeta1, g.varrho1, g.p1, g.g1, g.zeta2, g.varrho2, g.p2, g.g2, g.xi, c.k1, c.k2};
    for (int p = 0; p < 11; ++p) b.gain[p][i] = values[p];
    const double size = std::pow(10.0, -4.0 + 4.0 * u(rng));
    for (int j = 0; j < n; ++j) {
      const bool still = i % 5 == 0 || i % 7 == 0;
      b.e[j * k + i] = still ? 0.0 : size * sign(rng);
      b.ed[j * k + i] = i % 7 == 0 ? 0.0 : 2.0 * sign(rng);
      b.qdd[j * k + i] = 3.0 * sign(rng);
    }
  }
  return b;
}

class SurfaceLawLanesTest : public ::testing::TestWithParam<bool> {};

TEST_P(SurfaceLawLanesTest, EveryLaneAgreesWithTheScalarLaw) {
  const bool time_synchronized = GetParam();
  for (int n : {2, 3, 6}) {
    for (size_t k : {1, 8, 29}) {
      Batch b = RandomBatch(n, k, 41 + static_cast<unsigned>(n * 100 + k));
      b.Run(time_synchronized);
      double worst = 0.0;
      int inside = 0;
      for (size_t i = 0; i < k; ++i) {
        const SurfaceGains g = b.GainsOf(i);
        const SurfaceLaw law(g, time_synchronized);
        Eigen::VectorXd e(n), ed(n), qdd(n), sw(n), rate(n), v(n), s(n);
        for (int j = 0; j < n; ++j) e[j] = b.e[j * k + i], ed[j] = b.ed[j * k + i], qdd[j] = b.qdd[j * k + i];
        law.Compute(e, ed, qdd, sw, rate, v, s);
        inside += e.norm() <= g.xi;
        std::vector<double> want;
        for (const Eigen::VectorXd* x : {&sw, &rate, &v, &s}) want.insert(want.end(), x->data(), x->data() + n);
        const std::vector<double> got = b.Lane(i);
        for (size_t m = 0; m < got.size(); ++m) {
          ASSERT_TRUE(std::isfinite(got[m])) << "lane " << i << " output " << m;
          const double error = std::abs(got[m] - want[m]) / std::max(1.0, std::abs(want[m]));
          worst = std::max(worst, error);
          // Two joints, the batched engine's arm: the same bits (both compute sin, cos, exp
          // and log with lane_math.h's code). More joints: Eigen's squaredNorm sums in
          // another order than the lanes do, a few ULP.
          if (n == 2) ASSERT_EQ(got[m], want[m]) << "lane " << i << " of " << k << ", output " << m;
          ASSERT_LT(error, 1e-12) << n << " joints, lane " << i << " of " << k << ", output " << m << ": " << got[m]
                                  << " against " << want[m];
        }
      }
      if (k == 29) EXPECT_GT(inside, 0) << "no lane inside the xi-ball: the test misses a branch";
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", worst);
      RecordProperty("worst_" + std::to_string(n) + "_joints_" + std::to_string(k) + "_lanes", text);
    }
  }
}

TEST_P(SurfaceLawLanesTest, ALaneDependsOnItsOwnGainsAndStateOnly) {
  const bool time_synchronized = GetParam();
  Batch all = RandomBatch(6, 29, 7);
  all.Run(time_synchronized);
  for (size_t i = 0; i < 29; ++i) {
    Batch one(6, 1);
    for (int p = 0; p < 11; ++p) one.gain[p][0] = all.gain[p][i];
    for (int j = 0; j < 6; ++j) {
      one.e[j] = all.e[j * 29 + i], one.ed[j] = all.ed[j * 29 + i], one.qdd[j] = all.qdd[j * 29 + i];
    }
    one.Run(time_synchronized);
    const std::vector<double> a = one.Lane(0), b = all.Lane(i);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "lane " << i;
  }
}

TEST_P(SurfaceLawLanesTest, TheSameBitsOnEveryTargetWithFma) {
  test::ExpectTheSameBitsOnEveryTargetWithFma([&] {
    Batch b = RandomBatch(6, 29, 13);
    b.Run(GetParam());
    std::vector<double> all;
    for (size_t i = 0; i < 29; ++i) {
      const std::vector<double> lane = b.Lane(i);
      all.insert(all.end(), lane.begin(), lane.end());
    }
    return all;
  });
}

INSTANTIATE_TEST_SUITE_P(Laws, SurfaceLawLanesTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("time_synchronized") : std::string("elementwise");
                         });

}  // namespace
}  // namespace tstune
