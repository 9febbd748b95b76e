// Nanoseconds per dynamics call (M, C q' and G together) on the bundled URDFs: ChainArm,
// KDL's ChainDynParam (JntToMass + JntToCoriolis + JntToGravity) on the same URDF, and
// the closed-form TwoLinkArm, and the closed form and the chains 64 states at a time (the
// lane-batched code). Target: ChainArm on the UR5 under 1.5 us.
//   build/tests/bench/dynamics_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <random>
#include <string>
#include <vector>

#include "model/chain_lanes.h"
#include "model/two_link_lanes.h"
#include "support/kdl_from_urdf.h"
#include "support/temp_dir.h"
#include "tstune/model/chain_arm.h"
#include "tstune/model/lane_math.h"
#include "tstune/model/two_link_arm.h"
#include "tstune/model/urdf_chain.h"

namespace tstune {
namespace {

struct Arm {
  std::string file, tip;
  Eigen::Vector3d gravity;
};

std::string UrdfPath(const Arm& arm) { return TSTUNE_SOURCE_DIR "/configs/urdf/" + arm.file; }

// A fixed set of random states, cycled through so that branch predictors see no pattern.
struct States {
  explicit States(int n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int k = 0; k < kCount; ++k) {
      q.push_back(Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); }));
      qd.push_back(Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); }));
    }
  }
  static constexpr int kCount = 64;
  std::vector<Eigen::VectorXd> q, qd;
};

void RunModel(benchmark::State& state, const ArmModel& model) {
  const States states(model.dof());
  DynamicsTerms terms(model.dof());
  int k = 0;
  for (auto _ : state) {
    model.ComputeDynamics(states.q[k], states.qd[k], &terms);
    benchmark::DoNotOptimize(terms.mass.data());
    benchmark::DoNotOptimize(terms.coriolis_times_qd.data());
    benchmark::DoNotOptimize(terms.gravity.data());
    k = (k + 1) % States::kCount;
  }
}

void BM_ChainArm(benchmark::State& state, const Arm& arm) {
  SerialChain chain = LoadUrdfChain(UrdfPath(arm), "base_link", arm.tip);
  chain.gravity = arm.gravity;
  const ChainArm model(std::move(chain), {});
  RunModel(state, model);
}

// The same chain States::kCount states at a time through the lane-batched recursions
// (model/chain_lanes.h); the time is per state, as above.
void BM_ChainLanes(benchmark::State& state, const Arm& arm) {
  SerialChain chain = LoadUrdfChain(UrdfPath(arm), "base_link", arm.tip);
  chain.gravity = arm.gravity;
  const ChainConstants constants = MakeChainConstants(chain);
  const int n = chain.dof();
  constexpr size_t k = States::kCount;
  const States states(n);
  std::vector<double> q(n * k), qd(n * k), mass(n * n * k), cqd(n * k), gravity(n * k);
  for (size_t i = 0; i < k; ++i) {
    for (int j = 0; j < n; ++j) q[j * k + i] = states.q[i][j], qd[j * k + i] = states.qd[i][j];
  }
  for (auto _ : state) {
    ChainDynamicsLanes(constants, k, q.data(), qd.data(), mass.data(), cqd.data(), gravity.data());
    benchmark::DoNotOptimize(mass.data());
    benchmark::DoNotOptimize(cqd.data());
    benchmark::DoNotOptimize(gravity.data());
  }
  state.counters["ns_per_state"] = benchmark::Counter(static_cast<double>(state.iterations() * k),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(lane_math::Target());
}

void BM_Kdl(benchmark::State& state, const Arm& arm) {
  const KDL::Chain chain = test::KdlChainFromUrdf(test::FileText(UrdfPath(arm)), "base_link", arm.tip);
  KDL::ChainDynParam dynamics(chain, KDL::Vector(arm.gravity.x(), arm.gravity.y(), arm.gravity.z()));
  const int n = static_cast<int>(chain.getNrOfJoints());
  const States states(n);
  KDL::JntArray q(n), qd(n), coriolis(n), gravity(n);
  KDL::JntSpaceInertiaMatrix mass(n);
  int k = 0;
  for (auto _ : state) {
    q.data = states.q[k];
    qd.data = states.qd[k];
    dynamics.JntToMass(q, mass);
    dynamics.JntToCoriolis(q, qd, coriolis);
    dynamics.JntToGravity(q, gravity);
    benchmark::DoNotOptimize(mass.data.data());
    benchmark::DoNotOptimize(coriolis.data.data());
    benchmark::DoNotOptimize(gravity.data.data());
    k = (k + 1) % States::kCount;
  }
}

void BM_TwoLinkClosedForm(benchmark::State& state) { RunModel(state, TwoLinkArm(TwoLinkParameters::Paper())); }

// The same states States::kCount at a time through the lane-batched closed form
// (model/two_link_lanes.h); the time is per state, as above.
void BM_TwoLinkLanes(benchmark::State& state) {
  constexpr size_t k = States::kCount;
  const States states(2);
  std::vector<double> q(2 * k), qd(2 * k), mass(3 * k), cqd(2 * k), gravity(2 * k);
  for (size_t i = 0; i < k; ++i) {
    for (int j = 0; j < 2; ++j) q[j * k + i] = states.q[i][j], qd[j * k + i] = states.qd[i][j];
  }
  const TwoLinkParameters p = TwoLinkParameters::Paper();
  for (auto _ : state) {
    TwoLinkDynamicsLanes(p, k, q.data(), qd.data(), mass.data(), cqd.data(), gravity.data());
    benchmark::DoNotOptimize(mass.data());
    benchmark::DoNotOptimize(cqd.data());
    benchmark::DoNotOptimize(gravity.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(k));
  state.counters["ns_per_state"] = benchmark::Counter(static_cast<double>(state.iterations() * k),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(lane_math::Target());
}

const Arm kTwoLink{"two_link.urdf", "tip", {0.0, -9.81, 0.0}};
const Arm kPlanar3{"planar3.urdf", "tip", {0.0, -9.81, 0.0}};
const Arm kUr5{"ur5.urdf", "tool0", {0.0, 0.0, -9.81}};

BENCHMARK(BM_TwoLinkClosedForm);
BENCHMARK(BM_TwoLinkLanes);
BENCHMARK_CAPTURE(BM_ChainArm, two_link, kTwoLink);
BENCHMARK_CAPTURE(BM_ChainArm, planar3, kPlanar3);
BENCHMARK_CAPTURE(BM_ChainArm, ur5, kUr5);
BENCHMARK_CAPTURE(BM_ChainLanes, two_link, kTwoLink);
BENCHMARK_CAPTURE(BM_ChainLanes, planar3, kPlanar3);
BENCHMARK_CAPTURE(BM_ChainLanes, ur5, kUr5);
BENCHMARK_CAPTURE(BM_Kdl, two_link, kTwoLink);
BENCHMARK_CAPTURE(BM_Kdl, planar3, kPlanar3);
BENCHMARK_CAPTURE(BM_Kdl, ur5, kUr5);

}  // namespace
}  // namespace tstune

BENCHMARK_MAIN();
