// The closed loop's elementary functions one value at a time (tstune/model/lane_math.h):
// within their stated ULP of a long-double reference over the ranges the loop meets, the
// paired calls the same as the single ones, and the same bits on every SIMD target with
// FMA this CPU runs (the rule that lets a history replay on any of them).
#include "tstune/model/lane_math.h"
#include "support/simd_targets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace tstune {
namespace {

// |got - want| in units in the last place of want.
double Ulps(double got, long double want) {
  const double w = static_cast<double>(want);
  const double ulp = std::nextafter(std::abs(w), INFINITY) - std::abs(w);
  return static_cast<double>(std::abs(static_cast<long double>(got) - want) / ulp);
}

std::vector<double> Inputs(double lo, double hi, bool log_uniform, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(log_uniform ? std::log(lo) : lo, log_uniform ? std::log(hi) : hi);
  std::vector<double> x(4096);
  for (double& v : x) v = log_uniform ? std::exp(u(rng)) : u(rng);
  return x;
}

double WorstUlps(const std::vector<double>& x, double (*f)(double), long double (*reference)(long double)) {
  double worst = 0.0;
  for (double v : x) worst = std::max(worst, Ulps(f(v), reference(static_cast<long double>(v))));
  return worst;
}

TEST(LaneMath, EachFunctionIsWithinItsStatedUlps) {
  const std::vector<double> angles = Inputs(-7.0, 7.0, false, 1);
  EXPECT_LE(WorstUlps(angles, lane_math::Sin, sinl), 2.1);
  EXPECT_LE(WorstUlps(angles, lane_math::Cos, cosl), 2.1);
  EXPECT_LE(WorstUlps(Inputs(-40.0, 3.0, false, 2), lane_math::Exp, expl), 1.0);
  EXPECT_LE(WorstUlps(Inputs(1e-12, 10.0, true, 3), lane_math::Log, logl), 0.75);
  EXPECT_EQ(lane_math::Exp(0.0), 1.0);
  EXPECT_EQ(lane_math::Sin(0.0), 0.0);
}

TEST(LaneMath, PairedCallsGiveTheSingleCallsBits) {
  for (double x : Inputs(-7.0, 7.0, false, 4)) {
    double s = 0.0, c = 0.0;
    lane_math::SinCos(x, &s, &c);
    EXPECT_EQ(s, lane_math::Sin(x));
    EXPECT_EQ(c, lane_math::Cos(x));
    const double two[2] = {x, -0.5 * x};
    double s2[2], c2[2];
    lane_math::SinCos2(two, s2, c2);
    EXPECT_EQ(s2[0], s);
    EXPECT_EQ(c2[0], c);
    EXPECT_EQ(s2[1], lane_math::Sin(two[1]));
    EXPECT_EQ(c2[1], lane_math::Cos(two[1]));
  }
  EXPECT_EQ(lane_math::PowPositive(2.0, 0.7), lane_math::Exp(0.7 * lane_math::Log(2.0)));
}

TEST(LaneMath, TheSameBitsOnEveryTargetWithFma) {
  const std::vector<double> angles = Inputs(-7.0, 7.0, false, 5), exps = Inputs(-40.0, 3.0, false, 6),
                            logs = Inputs(1e-12, 10.0, true, 7);
  test::ExpectTheSameBitsOnEveryTargetWithFma([&] {
    std::vector<double> out;
    for (double x : angles) {
      out.push_back(lane_math::Sin(x));
      out.push_back(lane_math::Cos(x));
    }
    for (double x : exps) out.push_back(lane_math::Exp(x));
    for (double x : logs) out.push_back(lane_math::Log(x));
    return out;
  });
}

}  // namespace
}  // namespace tstune
