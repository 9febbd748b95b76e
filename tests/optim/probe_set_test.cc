// The central-difference probe set: its order (centre, then plus and minus per
// coordinate), one-sided probes at a bound, and the slopes it gives.
#include "optim/probe_set.h"

#include <gtest/gtest.h>

namespace tstune {
namespace {

TEST(ProbeSet, CentreThenPlusAndMinusOfEachCoordinate) {
  const Eigen::Vector2d lo(0.0, 0.0), hi(1.0, 1.0), step(0.1, 0.2);
  const ProbeSet probes(Eigen::Vector2d(0.5, 0.5), lo, hi, step, /*with_probes=*/true);
  ASSERT_EQ(probes.points().size(), 5u);
  EXPECT_EQ(probes.points()[ProbeSet::CentreAt()], Eigen::VectorXd(Eigen::Vector2d(0.5, 0.5)));
  EXPECT_EQ(probes.points()[ProbeSet::PlusAt(0)], Eigen::VectorXd(Eigen::Vector2d(0.6, 0.5)));
  EXPECT_EQ(probes.points()[ProbeSet::MinusAt(0)], Eigen::VectorXd(Eigen::Vector2d(0.4, 0.5)));
  EXPECT_EQ(probes.points()[ProbeSet::PlusAt(1)], Eigen::VectorXd(Eigen::Vector2d(0.5, 0.7)));
  EXPECT_EQ(probes.points()[ProbeSet::MinusAt(1)], Eigen::VectorXd(Eigen::Vector2d(0.5, 0.3)));
  EXPECT_DOUBLE_EQ(probes.Slope(0, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(probes.Slope(1, 0.2), 0.5);
}

TEST(ProbeSet, ClampsTheCentreAndProbesOneSidedAtABound) {
  const Eigen::Vector2d lo(0.0, 0.0), hi(1.0, 1.0), step(0.1, 0.1);
  const ProbeSet probes(Eigen::Vector2d(1.5, 0.0), lo, hi, step, /*with_probes=*/true);
  EXPECT_EQ(probes.centre(), Eigen::VectorXd(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_EQ(probes.points()[ProbeSet::PlusAt(0)][0], 1.0);
  EXPECT_DOUBLE_EQ(probes.points()[ProbeSet::MinusAt(0)][0], 0.9);
  EXPECT_DOUBLE_EQ(probes.points()[ProbeSet::PlusAt(1)][1], 0.1);
  EXPECT_EQ(probes.points()[ProbeSet::MinusAt(1)][1], 0.0);
  for (const Eigen::VectorXd& p : probes.points()) {
    EXPECT_TRUE((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) << p.transpose();
  }
  // One-sided: the width is the step, not twice it.
  EXPECT_DOUBLE_EQ(probes.Slope(0, 0.1), 1.0);
}

TEST(ProbeSet, ZeroWidthGivesZeroSlopeAndNoProbesOnlyTheCentre) {
  const Eigen::Vector2d lo(0.0, 2.0), hi(1.0, 2.0), step(0.1, 0.1);
  const ProbeSet probes(Eigen::Vector2d(0.5, 2.0), lo, hi, step, /*with_probes=*/true);
  EXPECT_EQ(probes.Slope(1, 3.0), 0.0);
  const ProbeSet centre_only(Eigen::Vector2d(0.5, 2.0), lo, hi, step, /*with_probes=*/false);
  EXPECT_FALSE(centre_only.has_probes());
  EXPECT_EQ(centre_only.points().size(), 1u);
}

// The probes' evaluations, in the set's order, give the gradient of a linear function.
TEST(ProbedEvaluations, SlopesOfALinearFunction) {
  const Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Ones(), step(0.01, 0.02, 0.03);
  ProbedEvaluations sweep{ProbeSet(Eigen::Vector3d(0.5, 0.5, 0.5), lo, hi, step, true), {}};
  const Eigen::Vector3d slope(2.0, -3.0, 0.5);
  for (const Eigen::VectorXd& p : sweep.probes.points()) {
    Evaluation e;
    e.cost = slope.dot(p);
    sweep.evaluations.push_back(e);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sweep.probes.Slope(i, sweep.plus(i).cost - sweep.minus(i).cost), slope[i], 1e-12) << i;
  }
  EXPECT_DOUBLE_EQ(sweep.centre().cost, 0.5 * slope.sum());
}

}  // namespace
}  // namespace tstune
