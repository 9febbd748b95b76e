// The fractional powers (sig_power.h): the scales the control law is built from, the vector
// functions on dynamic and fixed-size vectors, and the controller's law written with them.
#include "tstune/control/sig_power.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/law_testing.h"
#include "tstune/control/controller.h"

namespace tstune {
namespace {

TEST(SigPowerScale, IsTheNormToTheAMinusOneFromTheSquaredNorm) {
  for (double r : {1e-8, 0.03, 0.5, 1.0, 2.0, 40.0}) {
    EXPECT_NEAR(LogNorm(r * r), std::log(r), 1e-15 * std::max(1.0, std::abs(std::log(r))));
    for (double a : {0.3, 0.7, 1.0, 1.2, 2.5}) {
      const double expected = std::pow(r, a - 1.0);
      EXPECT_NEAR(SigPowerScale(LogNorm(r * r), a), expected, 1e-13 * expected) << "r " << r << " a " << a;
    }
  }
  EXPECT_EQ(SigPowerScale(LogNorm(4.0), 1.0), 1.0) << "a = 1 is the identity, exactly";
}

TEST(ElementwisePowerScale, IsTheMagnitudeToTheAMinusOne) {
  for (double m : {1e-6, 0.14, 1.0, 3.0}) {
    for (double a : {0.7, 1.2}) {
      // As the lanes compute it (lane_math.h), within a few ULP of libm's pow.
      EXPECT_EQ(ElementwisePowerScale(m, a), lane_math::Exp((a - 1.0) * lane_math::Log(m)));
      EXPECT_NEAR(ElementwisePowerScale(m, a), std::pow(m, a - 1.0), 1e-14 * std::pow(m, a - 1.0));
    }
  }
}

TEST(SigPower, KeepsDirectionAndScalesNormAsPower) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd x(5);
    for (int i = 0; i < 5; ++i) x[i] = u(rng);
    for (double a : {0.3, 0.7, 1.0, 1.2, 2.5}) {
      Eigen::VectorXd y(5);
      SigPower(x, a, y);
      EXPECT_NEAR(y.norm(), std::pow(x.norm(), a), 1e-12 * std::pow(x.norm(), a));
      EXPECT_LT(AngleBetween(x, y), 1e-12) << "sig^a must not turn x";
      EXPECT_GT(x.dot(y), 0.0);
    }
  }
}

TEST(SigPower, ZeroMapsToZero) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), y(3);
  y.setConstant(1.0);
  SigPower(x, 0.5, y);
  EXPECT_EQ(y.norm(), 0.0);
  Eigen::VectorXd z(2);
  z.setConstant(1.0);
  ElementwiseSigPower(Eigen::VectorXd::Zero(2), 0.5, z);
  EXPECT_EQ(z.norm(), 0.0);
}

TEST(SigPower, MayAliasAndWritesIntoBlocks) {
  Eigen::VectorXd x(3);
  x << 0.3, -0.4, 1.2;
  Eigen::VectorXd expected(3);
  SigPower(x, 0.7, expected);
  Eigen::VectorXd y = x;
  SigPower(y, 0.7, y);
  EXPECT_EQ(y, expected);
  Eigen::VectorXd big = Eigen::VectorXd::Zero(5);
  SigPower(x, 0.7, big.segment(1, 3));
  EXPECT_EQ(big.segment(1, 3), expected);
  EXPECT_EQ(big[0], 0.0);
  EXPECT_EQ(big[4], 0.0);
}

TEST(SigPower, FixedSizeGivesTheSameBitsWithoutAllocating) {
  const Eigen::Vector2d x(0.5, -0.14);
  Eigen::VectorXd dynamic_x = x, dynamic_y(2), dynamic_z(2);
  SigPower(dynamic_x, 0.7, dynamic_y);
  ElementwiseSigPower(dynamic_x, 0.7, dynamic_z);
  Eigen::Vector2d y, z;
  Eigen::internal::set_is_malloc_allowed(false);  // EIGEN_RUNTIME_NO_MALLOC: asserts on a heap call
  SigPower(x, 0.7, y);
  ElementwiseSigPower(x, 0.7, z);
  const double angle = AngleBetween(x, y);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(y[0], dynamic_y[0]);
  EXPECT_EQ(y[1], dynamic_y[1]);
  EXPECT_EQ(z[0], dynamic_z[0]);
  EXPECT_EQ(z[1], dynamic_z[1]);
  EXPECT_LT(angle, 1e-15);
}

TEST(SigPower, ElementwiseTurnsTheVectorUnlessAIsOne) {
  Eigen::VectorXd x(2), y(2), z(2);
  x << 0.5, -0.14;
  ElementwiseSigPower(x, 0.7, y);
  EXPECT_NEAR(y[0], std::pow(0.5, 0.7), 1e-15);
  EXPECT_NEAR(y[1], -std::pow(0.14, 0.7), 1e-15);
  EXPECT_GT(AngleBetween(x, y), 1e-2) << "the element-wise power changes the direction";
  ElementwiseSigPower(x, 1.0, z);
  EXPECT_LT(AngleBetween(x, z), 1e-15);
}

TEST(AngleBetween, AccurateNearZeroAndPi) {
  Eigen::VectorXd a(2), b(2);
  a << 1.0, 0.0;
  b << std::cos(1e-9), std::sin(1e-9);
  EXPECT_NEAR(AngleBetween(a, b), 1e-9, 1e-18);
  b << -1.0, 1e-9;
  EXPECT_NEAR(AngleBetween(a, b), M_PI - 1e-9, 1e-15);
  EXPECT_EQ(AngleBetween(a, Eigen::VectorXd::Zero(2)), 0.0);
}

TEST(AngleBetween, TakesAMatrixColumnAndAVector) {
  Eigen::MatrixXd m(2, 3);
  m << 1.0, 0.0, 2.0, 0.0, 1.0, 2.0;
  const Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(AngleBetween(m.col(1), x), M_PI / 2, 1e-15);
  EXPECT_NEAR(AngleBetween(m.col(2), x), M_PI / 4, 1e-15);
}

// The controller's law outside the xi-ball, written with this header's functions: the same
// numbers to rounding, for both laws (e large enough that the surface is the power one).
TEST(SigPower, IsWhatTheControlLawApplies) {
  const Gains g;
  for (ControlLaw law : {ControlLaw::kTimeSynchronized, ControlLaw::kElementwise}) {
    const SurfaceLaw controller(g.surface(), law == ControlLaw::kTimeSynchronized);
    const Eigen::Vector2d e(0.3, -0.2), ed(-0.2, 0.4), qdd_ref(0.05, -0.02);
    Eigen::Vector2d sw, sw_rate, v, s;
    test::ComputeSurfaceLaw(controller, e, ed, qdd_ref, sw, sw_rate, v, s);

    const bool ts = law == ControlLaw::kTimeSynchronized;
    auto power = [ts](const Eigen::Vector2d& x, double a) {
      Eigen::Vector2d out;
      if (ts)
        SigPower(x, a, out);
      else
        ElementwiseSigPower(x, a, out);
      return out;
    };
    const Eigen::Vector2d expected_sw = g["zeta1"] * power(e, g["p1"]) + g["varrho1"] * power(e, g["g1"]);
    EXPECT_LT((sw - expected_sw).norm(), 1e-15) << ControlLawToString(law);
    EXPECT_LT((s - (ed + expected_sw)).norm(), 1e-15) << ControlLawToString(law);
    const Eigen::Vector2d expected_v =
        qdd_ref - sw_rate - g["zeta2"] * power(s, g["p2"]) - g["varrho2"] * power(s, g["g2"]);
    EXPECT_LT((v - expected_v).norm(), 1e-14) << ControlLawToString(law);
  }
}

}  // namespace
}  // namespace tstune
