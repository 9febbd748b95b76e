// The mass-matrix solver: LDL^T without square roots, for fixed and dynamic sizes.
#include "sim/small_ldlt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace tstune {
namespace {

template <int N>
void ExpectSolvesLikeEigen(int n, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd spd = a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  SmallLdltT<N> ldlt(n);
  const Eigen::Matrix<double, N, N> m = spd;
  ASSERT_TRUE(ldlt.Compute(m));
  Eigen::Matrix<double, N, 1> x = b;
  ldlt.SolveInPlace(x);
  const Eigen::VectorXd expected = spd.llt().solve(b);
  EXPECT_LT((Eigen::VectorXd(x) - expected).norm(), 1e-10 * expected.norm()) << "n = " << n;
  EXPECT_LT((spd * Eigen::VectorXd(x) - b).norm(), 1e-10) << "n = " << n;
}

TEST(SmallLdlt, SolvesSymmetricPositiveDefiniteSystems) {
  ExpectSolvesLikeEigen<2>(2, 1);
  ExpectSolvesLikeEigen<3>(3, 2);
  for (int n : {1, 2, 4, 7}) ExpectSolvesLikeEigen<Eigen::Dynamic>(n, 10 + n);
}

TEST(SmallLdlt, RejectsMatricesThatAreNotPositiveDefinite) {
  SmallLdlt ldlt(2);
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_FALSE(ldlt.Compute(indefinite));
  Eigen::Matrix2d semidefinite;
  semidefinite << 1.0, 1.0, 1.0, 1.0;
  EXPECT_FALSE(ldlt.Compute(semidefinite));
  Eigen::Matrix2d not_a_number = Eigen::Matrix2d::Identity();
  not_a_number(1, 1) = std::nan("");
  EXPECT_FALSE(ldlt.Compute(not_a_number));
}

}  // namespace
}  // namespace tstune
