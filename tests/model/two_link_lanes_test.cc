// The two-link arm at K states in one pass (model/two_link_lanes.h): every lane the same
// bits as the scalar model (TwoLinkArm::FillDynamics, on lane_math.h's sin and cos), a
// lane's bits independent of the batch it is in, and the same bits on every SIMD target
// with FMA this CPU runs.
#include "model/two_link_lanes.h"
#include "support/simd_targets.h"
#include "tstune/model/friction.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace tstune {
namespace {

struct Batch {
  explicit Batch(size_t k) : lanes(k), q(2 * k), qd(2 * k), mass(3 * k), cqd(2 * k), gravity(2 * k) {}
  size_t lanes;
  std::vector<double> q, qd, mass, cqd, gravity;
  void Run(const TwoLinkParameters& p) {
    TwoLinkDynamicsLanes(p, lanes, q.data(), qd.data(), mass.data(), cqd.data(), gravity.data());
  }
  std::vector<double> Outputs() const {
    std::vector<double> all = mass;
    all.insert(all.end(), cqd.begin(), cqd.end());
    all.insert(all.end(), gravity.begin(), gravity.end());
    return all;
  }
};

Batch RandomBatch(size_t k, unsigned seed) {
  Batch b(k);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-7.0, 7.0), rate(-5.0, 5.0);
  for (double& v : b.q) v = angle(rng);
  for (double& v : b.qd) v = rate(rng);
  return b;
}

// The paper's arm and another (every parameter changed, centres of mass off mid-length).
std::vector<TwoLinkParameters> Arms() {
  TwoLinkParameters other;
  other.link_mass = {3.1, 1.7};
  other.link_length = {0.5, 0.42};
  other.com_distance = {0.21, 0.3};
  other.link_inertia = {0.07, 0.02};
  other.gravity = 9.80665;
  return {TwoLinkParameters::Paper(), other};
}

TEST(TwoLinkLanes, EveryLaneAgreesWithTheScalarModel) {
  for (const TwoLinkParameters& p : Arms()) {
    const TwoLinkArm scalar(p);
    for (size_t k : {1, 7, 8, 37}) {  // a remainder of every size, and none
      Batch b = RandomBatch(k, 5 + static_cast<unsigned>(k));
      b.Run(p);
      DynamicsTerms t(2);
      double worst = 0.0;
      for (size_t i = 0; i < k; ++i) {
        scalar.ComputeDynamics(Eigen::Vector2d(b.q[i], b.q[k + i]), Eigen::Vector2d(b.qd[i], b.qd[k + i]), &t);
        const double got[] = {b.mass[i],    b.mass[k + i], b.mass[2 * k + i], b.cqd[i],
                              b.cqd[k + i], b.gravity[i],  b.gravity[k + i]};
        const double want[] = {t.mass(0, 0),           t.mass(0, 1), t.mass(1, 1), t.coriolis_times_qd[0],
                               t.coriolis_times_qd[1], t.gravity[0], t.gravity[1]};
        for (int j = 0; j < 7; ++j) {
          const double error = std::abs(got[j] - want[j]) / std::max(1.0, std::abs(want[j]));
          worst = std::max(worst, error);
          EXPECT_EQ(got[j], want[j]) << "lane " << i << " of " << k << ", entry " << j << ": " << got[j] << " against "
                                     << want[j];
        }
      }
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", worst);
      RecordProperty("worst_relative_error_" + std::to_string(k), text);
    }
  }
}

// The plant's forward dynamics for K lanes against the scalar formula: M^-1 (Omega tau +
// Delta - C q' - G - F(q') - tau_d) with TwoLinkArm, Friction::Tanh and Eigen's solve.
TEST(TwoLinkLanes, AccelerationAgreesWithTheScalarPlant) {
  const TwoLinkForces forces{{0.7, 1.0}, {0.3, -0.2}, {1.5, -0.8}, {0.5, 0.2}, {0.2, 0.0}, {0.01, 0.05}};
  for (const TwoLinkParameters& p : Arms()) {
    const TwoLinkArm scalar(p);
    for (size_t k : {3, 8, 13}) {
      Batch b = RandomBatch(k, 71 + static_cast<unsigned>(k));
      std::vector<double> tau(2 * k), qdd(2 * k);
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(-20.0, 20.0);
      for (double& t : tau) t = u(rng);
      b.qd[0] = 1e-4;  // inside the friction's smoothing
      TwoLinkAccelerationLanes(p, forces, k, b.q.data(), b.qd.data(), tau.data(), qdd.data());
      DynamicsTerms t(2);
      for (size_t i = 0; i < k; ++i) {
        const Eigen::Vector2d q(b.q[i], b.q[k + i]), qd(b.qd[i], b.qd[k + i]);
        scalar.ComputeDynamics(q, qd, &t);
        Eigen::Vector2d rhs;
        for (int j = 0; j < 2; ++j) {
          double f = forces.viscous[j] * qd[j];
          if (forces.coulomb[j] != 0.0) f += forces.coulomb[j] * Friction::Tanh(qd[j] / forces.smoothing_velocity[j]);
          rhs[j] = forces.effectiveness[j] * tau[j * k + i] + forces.bias[j] - t.coriolis_times_qd[j] - t.gravity[j] -
                   f - forces.disturbance[j];
        }
        const Eigen::Vector2d want = t.mass.ldlt().solve(rhs);
        for (int j = 0; j < 2; ++j) {
          EXPECT_NEAR(qdd[j * k + i], want[j], 1e-12 * std::max(1.0, std::abs(want[j])))
              << "lane " << i << " joint " << j;
        }
      }
    }
  }
  // A non-finite state gives NaN, not a stale solve.
  Batch b = RandomBatch(8, 3);
  b.q[2] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> tau(16, 1.0), qdd(16);
  TwoLinkAccelerationLanes(TwoLinkParameters::Paper(), forces, 8, b.q.data(), b.qd.data(), tau.data(), qdd.data());
  EXPECT_TRUE(std::isnan(qdd[2]) && std::isnan(qdd[8 + 2]));
  EXPECT_TRUE(std::isfinite(qdd[3]) && std::isfinite(qdd[8 + 3]));
}

TEST(TwoLinkLanes, ALaneDependsOnItsOwnStateOnly) {
  const TwoLinkParameters p = TwoLinkParameters::Paper();
  Batch all = RandomBatch(37, 11);
  all.Run(p);
  // Each state alone, and the batch reversed: the same bits in its lane.
  std::vector<size_t> order(37);
  std::iota(order.begin(), order.end(), 0);
  std::reverse(order.begin(), order.end());
  Batch reversed(37);
  for (size_t i = 0; i < 37; ++i) {
    for (int j = 0; j < 2; ++j) {
      reversed.q[j * 37 + i] = all.q[j * 37 + order[i]];
      reversed.qd[j * 37 + i] = all.qd[j * 37 + order[i]];
    }
  }
  reversed.Run(p);
  for (size_t i = 0; i < 37; ++i) {
    Batch one(1);
    for (int j = 0; j < 2; ++j) one.q[j] = all.q[j * 37 + i], one.qd[j] = all.qd[j * 37 + i];
    one.Run(p);
    const size_t r = 36 - i;  // where lane i went in the reversed batch
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(std::memcmp(&one.mass[j], &all.mass[j * 37 + i], sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&reversed.mass[j * 37 + r], &all.mass[j * 37 + i], sizeof(double)), 0) << i;
    }
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(std::memcmp(&one.cqd[j], &all.cqd[j * 37 + i], sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&one.gravity[j], &all.gravity[j * 37 + i], sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&reversed.gravity[j * 37 + r], &all.gravity[j * 37 + i], sizeof(double)), 0) << i;
    }
  }
}

// A history must replay on every CPU with FMA: AVX2 and the AVX-512 targets give one
// result. (The targets without FMA give another, still within the scalar model's few ULP.)
TEST(TwoLinkLanes, TheSameBitsOnEveryTargetWithFma) {
  test::ExpectTheSameBitsOnEveryTargetWithFma([] {
    Batch b = RandomBatch(37, 23);
    b.Run(TwoLinkParameters::Paper());
    return b.Outputs();
  });
}

}  // namespace
}  // namespace tstune
