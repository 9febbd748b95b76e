// Preconditions a C++ caller can break (programmer errors): a Scenario built by hand with
// inconsistent sizes or a non-positive step or duration, and a Trajectory appended past its
// capacity. TSTUNE_CHECK (src/sim/check.h) aborts on them, Release builds included, with
// file:line and the condition on stderr.
#include "sim/simulation.h"
#include "tstune/sim/simulator.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "tstune/control/controller.h"
#include "tstune/model/two_link_arm.h"
#include "tstune/sim/scenario.h"
#include "tstune/sim/trajectory.h"

namespace tstune {
namespace {

// A three-joint stand-in (unit masses, no coupling), enough to be handed to SimulationT<2>.
class ThreeUnitMasses final : public ArmModel {
 public:
  int dof() const override { return 3; }
  void FillDynamics(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                    Eigen::Ref<Eigen::MatrixXd> mass, Eigen::Ref<Eigen::VectorXd> coriolis_times_qd,
                    Eigen::Ref<Eigen::VectorXd> gravity) const override {
    mass.setIdentity();
    coriolis_times_qd.setZero();
    gravity.setZero();
  }
  void FillCoriolisMatrix(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                          Eigen::Ref<Eigen::MatrixXd> coriolis) const override {
    coriolis.setZero();
  }
  std::vector<JointInfo> Joints() const override { return std::vector<JointInfo>(3); }
  double PotentialEnergy(const Eigen::Ref<const Eigen::VectorXd>&) const override { return 0.0; }
  std::unique_ptr<ArmModel> Perturbed(const PlantPerturbation&) const override {
    return std::make_unique<ThreeUnitMasses>();
  }
  ArmDescription Description() const override { return {"three_unit_masses", {}, {}, {}}; }
};

class Preconditions : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
  // A short paper run: valid as it stands, each test breaks one thing.
  static Scenario Valid() {
    Scenario s = Scenario::Paper();
    s.duration = 0.01;
    return s;
  }
  Trajectory Run(const Scenario& scenario) const { return Simulate(arm_, controller_, scenario); }

  std::shared_ptr<const ArmModel> arm_ = std::make_shared<TwoLinkArm>(TwoLinkParameters::Paper());
  ControllerSettings controller_;
};

TEST_F(Preconditions, TheValidScenarioRuns) { EXPECT_EQ(Run(Valid()).status, SimulationStatus::kCompleted); }

TEST_F(Preconditions, InitialStatesOfAnotherSize) {
  Scenario s = Valid();
  s.initial_q = Eigen::VectorXd::Zero(3);
  EXPECT_DEATH(Run(s), "scenario.cc:[0-9]+: TSTUNE_CHECK failed: scenario.initial_q.size\\(\\) == n");
  s = Valid();
  s.initial_qd.resize(0);
  EXPECT_DEATH(Run(s), "scenario.initial_qd.size\\(\\) == n");
  s = Valid();
  s.initial_observer_error = Eigen::VectorXd::Zero(1);
  EXPECT_DEATH(Run(s), "scenario.initial_observer_error.size\\(\\) == n");
}

TEST_F(Preconditions, SignalsFrictionFaultsAndLimitsOfAnotherSize) {
  Scenario s = Valid();
  s.reference = Waveform(3);
  EXPECT_DEATH(Run(s), "ValidWaveform\\(scenario.reference, n\\)");
  s = Valid();
  s.disturbance.terms().push_back({2, WaveShape::kSin, 1.0, 1.0, 0.0, 0.0});  // channel 2 of 2
  EXPECT_DEATH(Run(s), "ValidWaveform\\(scenario.disturbance, n\\)");
  s = Valid();
  s.friction = Friction::Default(3);
  EXPECT_DEATH(Run(s), "scenario.friction.viscous.size\\(\\) == n");
  s = Valid();
  ActuatorFault fault;
  fault.joint = 2;
  s.faults = ActuatorFaults({fault});
  EXPECT_DEATH(Run(s), "fault.joint >= 0 && fault.joint < n");
  s = Valid();
  s.torque_limit = Eigen::VectorXd::Constant(3, 5.0);
  EXPECT_DEATH(Run(s), "scenario.torque_limit.size\\(\\)");
}

TEST_F(Preconditions, NonPositiveOrNonFiniteStepDurationAndRate) {
  for (double dt : {0.0, -1e-4, std::numeric_limits<double>::quiet_NaN()}) {
    Scenario s = Valid();
    s.dt = dt;
    EXPECT_DEATH(Run(s), "PositiveFinite\\(scenario.dt\\)") << dt;
  }
  for (double duration : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    Scenario s = Valid();
    s.duration = duration;
    EXPECT_DEATH(Run(s), "PositiveFinite\\(scenario.duration\\)") << duration;
  }
  Scenario s = Valid();
  s.sample_rate = 0.0;
  EXPECT_DEATH(Run(s), "PositiveFinite\\(scenario.sample_rate\\)");
  s = Valid();
  s.dt = 2e-3;  // longer than the 1 ms sample period
  EXPECT_DEATH(Run(s), "DtDividesTheSamplePeriod\\(scenario\\)");
  s.dt = 3e-4;  // not a divisor of it
  EXPECT_DEATH(Run(s), "DtDividesTheSamplePeriod\\(scenario\\)");
}

TEST_F(Preconditions, NoModelOrAFixedSizeOfAnotherJointCount) {
  EXPECT_DEATH(Simulate(nullptr, controller_, Valid()), "nominal != nullptr");
  EXPECT_DEATH(SimulationT<2>(std::make_shared<ThreeUnitMasses>(), controller_, Valid()),
               "fixed_size == Eigen::Dynamic \\|\\| fixed_size == n");
}

TEST_F(Preconditions, AppendPastTheCapacityOrOfAnotherSize) {
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  Trajectory tr(2, 1);
  tr.Append(0.0, x, x, x, x, x, x, x);
  EXPECT_EQ(tr.size(), 1);
  EXPECT_DEATH(tr.Append(0.1, x, x, x, x, x, x, x),
               "trajectory.cc:[0-9]+: TSTUNE_CHECK failed: size_ < time.size\\(\\)");
  Trajectory fresh(2, 4);
  const Eigen::VectorXd three = Eigen::VectorXd::Zero(3);
  EXPECT_DEATH(fresh.Append(0.0, x, x, three, x, x, x, x), "q_ref_t.size\\(\\) == q.rows\\(\\)");
}

}  // namespace
}  // namespace tstune
