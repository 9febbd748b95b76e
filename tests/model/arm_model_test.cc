// The structural properties of the two-link model that the controller's stability argument
// relies on (symmetric positive definite M, M' - 2C skew, G the gradient of the potential,
// kinetic energy 1/2 q'^T M q'). No external library: the KDL cross-check is
// arm_model_kdl_test, built when orocos KDL is found.
#include "tstune/model/two_link_arm.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <memory>
#include <random>

namespace tstune {
namespace {

Eigen::Vector2d RandomVector(std::mt19937* rng, double bound) {
  std::uniform_real_distribution<double> u(-bound, bound);
  const double a = u(*rng);
  const double b = u(*rng);
  return Eigen::Vector2d(a, b);
}

// dM/dt along q' by central differences: sum_k dM/dq_k q'_k.
Eigen::Matrix2d MassRate(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const double h = 1e-6;
  DynamicsTerms plus(2), minus(2);
  model.ComputeDynamics(q + h * qd, qd, &plus);
  model.ComputeDynamics(q - h * qd, qd, &minus);
  return (plus.mass - minus.mass) / (2.0 * h);
}

TEST(TwoLinkArm, MassIsSymmetricPositiveDefiniteAndMdotMinus2CIsSkew) {
  const TwoLinkArm arm(TwoLinkParameters::Paper());
  std::mt19937 rng(21);
  DynamicsTerms terms(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q = RandomVector(&rng, M_PI);
    const Eigen::Vector2d qd = RandomVector(&rng, 3.0);
    arm.ComputeDynamics(q, qd, &terms);
    Eigen::Matrix2d coriolis;
    arm.FillCoriolisMatrix(q, qd, coriolis);
    EXPECT_LT((coriolis * qd - terms.coriolis_times_qd).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(terms.mass(0, 1), terms.mass(1, 0));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(terms.mass);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 1e-4) << "q = " << q.transpose();
    // The Christoffel form of C: N = M' - 2C is skew, x^T N x = 0 (passivity).
    const Eigen::Matrix2d n = MassRate(arm, q, qd) - 2.0 * coriolis;
    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
    EXPECT_GT(n.cwiseAbs().maxCoeff(), 1e-3) << "a trivially zero N would test nothing";
  }
}

TEST(TwoLinkArm, GravityIsTheGradientOfThePotentialEnergy) {
  std::mt19937 rng(31);
  PlantPerturbation perturbation;
  perturbation.payload_mass = 0.3;
  perturbation.inertia_scale = 1.2;
  const TwoLinkArm nominal(TwoLinkParameters::Paper());
  const std::unique_ptr<ArmModel> perturbed = nominal.Perturbed(perturbation);
  const ArmModel* models[] = {&nominal, perturbed.get()};
  for (const ArmModel* model : models) {
    DynamicsTerms terms(2);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector2d q = RandomVector(&rng, M_PI);
      model->ComputeDynamics(q, Eigen::Vector2d::Zero(), &terms);
      const double h = 1e-6;
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector2d step = h * Eigen::Vector2d::Unit(k);
        const double derivative = (model->PotentialEnergy(q + step) - model->PotentialEnergy(q - step)) / (2.0 * h);
        EXPECT_NEAR(derivative, terms.gravity[k], 1e-7) << "q = " << q.transpose() << ", k = " << k;
      }
    }
  }
}

TEST(TwoLinkArm, KineticEnergyIsHalfQdMQd) {
  // With a hand-computed case: q2 = 0 makes the arm one rigid body of known inertia.
  const TwoLinkParameters p = TwoLinkParameters::Paper();
  const TwoLinkArm arm(p);
  DynamicsTerms terms(2);
  const Eigen::Vector2d q(0.4, 0.0), qd(1.5, 0.0);
  const double about_joint1 = p.link_inertia[0] + p.link_mass[0] * p.com_distance[0] * p.com_distance[0] +
                              p.link_inertia[1] + p.link_mass[1] * std::pow(p.link_length[0] + p.com_distance[1], 2);
  EXPECT_NEAR(arm.KineticEnergy(q, qd, &terms), 0.5 * about_joint1 * 1.5 * 1.5, 1e-14);
}

}  // namespace
}  // namespace tstune
