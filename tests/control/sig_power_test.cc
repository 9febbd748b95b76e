#include "tstune/control/sig_power.h"

#include <gtest/gtest.h>

#include <random>

namespace tstune {
namespace {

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
}

}  // namespace
}  // namespace tstune
