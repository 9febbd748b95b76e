// The cubic RBF interpolant of the surrogate island: exact at its centers, exact for
// linear functions everywhere (its tail), several columns from one fit, and a refusal
// when the centers cannot determine the tail.
#include "optim/cubic_rbf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace tstune {
namespace {

std::vector<Eigen::VectorXd> RandomCenters(int count, int d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> centers(count, Eigen::VectorXd(d));
  for (Eigen::VectorXd& c : centers) {
    for (int i = 0; i < d; ++i) c[i] = unit(rng);
  }
  return centers;
}

TEST(CubicRbf, InterpolatesItsCentersAndReproducesLinearFunctions) {
  const int d = 4, n = 30;
  const std::vector<Eigen::VectorXd> centers = RandomCenters(n, d, 5);
  const Eigen::Vector4d slope(0.5, -2.0, 3.0, 0.25);
  Eigen::MatrixXd values(n, 2);
  for (int i = 0; i < n; ++i) {
    values(i, 0) = std::sin(3.0 * centers[i][0]) + centers[i].squaredNorm();  // curved
    values(i, 1) = 1.5 + slope.dot(centers[i]);                               // linear
  }
  CubicRbf model;
  ASSERT_TRUE(model.Fit(centers, values));
  ASSERT_FALSE(model.empty());
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd s = model.Predict(centers[i]);
    ASSERT_EQ(s.size(), 2);
    EXPECT_NEAR(s[0], values(i, 0), 1e-8) << i;
    EXPECT_NEAR(s[1], values(i, 1), 1e-8) << i;
  }
  // Away from the centers a linear function is its own interpolant (the lambdas vanish).
  for (const Eigen::VectorXd& u : RandomCenters(20, d, 7)) EXPECT_NEAR(model.Predict(u)[1], 1.5 + slope.dot(u), 1e-8);
}

// Closer to the truth with more centers (worst error over 200 probes 0.26 with 20, 0.068
// with 160): the model converges, it does not just pass through its points.
TEST(CubicRbf, ErrorFallsWithMoreCenters) {
  const int d = 3;
  auto f = [](const Eigen::VectorXd& u) { return std::exp(u[0]) * std::cos(2.0 * u[1]) + u[2] * u[2]; };
  const std::vector<Eigen::VectorXd> probes = RandomCenters(200, d, 11);
  double errors[2];
  int k = 0;
  for (int n : {20, 160}) {
    const std::vector<Eigen::VectorXd> centers = RandomCenters(n, d, 13);
    Eigen::MatrixXd values(n, 1);
    for (int i = 0; i < n; ++i) values(i, 0) = f(centers[i]);
    CubicRbf model;
    ASSERT_TRUE(model.Fit(centers, values));
    double worst = 0.0;
    for (const Eigen::VectorXd& u : probes) worst = std::max(worst, std::abs(model.Predict(u)[0] - f(u)));
    errors[k++] = worst;
  }
  EXPECT_LT(errors[1], 0.4 * errors[0]) << errors[0] << " -> " << errors[1];
}

// The batch prediction the island uses is the pointwise one (to round-off of the
// distances through matrix products).
TEST(CubicRbf, PredictManyIsPredictAtEveryPoint) {
  const int d = 5, n = 40;
  const std::vector<Eigen::VectorXd> centers = RandomCenters(n, d, 17);
  Eigen::MatrixXd values(n, 3);
  for (int i = 0; i < n; ++i) values.row(i) << centers[i].sum(), std::cos(centers[i][1]), centers[i].squaredNorm();
  CubicRbf model;
  ASSERT_TRUE(model.Fit(centers, values));
  const std::vector<Eigen::VectorXd> probes = RandomCenters(25, d, 19);
  Eigen::MatrixXd at(d, 25);
  for (int k = 0; k < 25; ++k) at.col(k) = probes[k];
  const Eigen::MatrixXd many = model.PredictMany(at);
  ASSERT_EQ(many.rows(), 3);
  ASSERT_EQ(many.cols(), 25);
  for (int k = 0; k < 25; ++k) EXPECT_LT((many.col(k) - model.Predict(probes[k])).norm(), 1e-7) << k;
  const Eigen::MatrixXd r = PairwiseDistances(at, at);
  for (int k = 0; k < 25; ++k) {
    EXPECT_NEAR(r(k, k), 0.0, 1e-7);
    EXPECT_NEAR(r(k, (k + 1) % 25), (probes[k] - probes[(k + 1) % 25]).norm(), 1e-9);
  }
}

TEST(CubicRbf, RefusesCentersThatLeaveTheTailUndetermined) {
  // Three centers on a line in 2-d: the linear tail's plane is not determined.
  const std::vector<Eigen::VectorXd> line = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.5, 0.5),
                                             Eigen::Vector2d(1.0, 1.0)};
  CubicRbf model;
  EXPECT_FALSE(model.Fit(line, Eigen::MatrixXd::Ones(3, 1)));
  EXPECT_TRUE(model.empty());
  EXPECT_FALSE(model.Fit({}, Eigen::MatrixXd(0, 1)));
}

}  // namespace
}  // namespace tstune
