// The closed-form two-link model against an independent rigid-body library (orocos KDL).
// Built only when CMake finds orocos_kdl; the physics that needs no KDL is arm_model_test.
#include "tstune/model/two_link_arm.h"

#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <memory>
#include <random>

namespace tstune {
namespace {

// The planar arm as a KDL chain. KDL expresses a segment's inertia about its tip frame
// (the frame after f_tip), so the centre of mass sits at lc - l from it; the rotational
// inertia is about the centre of mass, as KDL's RigidBodyInertia expects. An optional
// point mass at the tip of link 2 is a third, fixed segment.
KDL::Chain MakeChain(const TwoLinkParameters& p, double payload_mass) {
  KDL::Chain chain;
  for (int i = 0; i < 2; ++i) {
    const double l = p.link_length[i];
    const KDL::RigidBodyInertia inertia(p.link_mass[i], KDL::Vector(p.com_distance[i] - l, 0.0, 0.0),
                                        KDL::RotationalInertia(0.0, 0.0, p.link_inertia[i], 0.0, 0.0, 0.0));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(l, 0.0, 0.0)), inertia));
  }
  if (payload_mass > 0.0) {
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(), KDL::RigidBodyInertia(payload_mass)));
  }
  return chain;
}

struct KdlTerms {
  Eigen::Matrix2d mass;
  Eigen::Vector2d coriolis_times_qd, gravity;
};

KdlTerms KdlDynamics(const KDL::Chain& chain, double gravity, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  // Angles from the horizontal, gravity along -y.
  KDL::ChainDynParam dynamics(chain, KDL::Vector(0.0, -gravity, 0.0));
  KDL::JntArray kq(2), kqd(2), coriolis(2), g(2);
  for (int i = 0; i < 2; ++i) {
    kq(i) = q[i];
    kqd(i) = qd[i];
  }
  KDL::JntSpaceInertiaMatrix mass(2);
  EXPECT_GE(dynamics.JntToMass(kq, mass), 0);
  EXPECT_GE(dynamics.JntToCoriolis(kq, kqd, coriolis), 0);
  EXPECT_GE(dynamics.JntToGravity(kq, g), 0);
  KdlTerms out;
  out.mass = mass.data;
  out.coriolis_times_qd = coriolis.data;
  out.gravity = g.data;
  return out;
}

Eigen::Vector2d RandomVector(std::mt19937* rng, double bound) {
  std::uniform_real_distribution<double> u(-bound, bound);
  const double a = u(*rng);
  const double b = u(*rng);
  return Eigen::Vector2d(a, b);
}

void ExpectMatchesKdl(const ArmModel& model, const KDL::Chain& chain, double gravity, unsigned seed) {
  std::mt19937 rng(seed);
  DynamicsTerms terms(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q = RandomVector(&rng, M_PI);
    const Eigen::Vector2d qd = RandomVector(&rng, 3.0);
    model.ComputeDynamics(q, qd, &terms);
    const KdlTerms kdl = KdlDynamics(chain, gravity, q, qd);
    EXPECT_LT((terms.mass - kdl.mass).cwiseAbs().maxCoeff(), 1e-10) << "q = " << q.transpose();
    EXPECT_LT((terms.coriolis_times_qd - kdl.coriolis_times_qd).cwiseAbs().maxCoeff(), 1e-10)
        << "q = " << q.transpose() << ", qd = " << qd.transpose();
    EXPECT_LT((terms.gravity - kdl.gravity).cwiseAbs().maxCoeff(), 1e-10) << "q = " << q.transpose();
    // The matrix C and the product C q' must describe the same vector.
    Eigen::MatrixXd coriolis(2, 2);
    model.FillCoriolisMatrix(q, qd, coriolis);
    EXPECT_LT((coriolis * qd - terms.coriolis_times_qd).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(TwoLinkArm, MatchesKdlAtRandomStates) {
  const TwoLinkParameters p = TwoLinkParameters::Paper();
  const TwoLinkArm arm(p);
  ExpectMatchesKdl(arm, MakeChain(p, 0.0), p.gravity, 11);
}

TEST(TwoLinkArm, NonDefaultGeometryMatchesKdl) {
  // Centres of mass off the mid-points, so that lc and l cannot be confused.
  TwoLinkParameters p;
  p.link_mass = {1.3, 0.6};
  p.link_length = {0.42, 0.27};
  p.com_distance = {0.1, 0.2};
  p.link_inertia = {0.011, 0.004};
  p.gravity = 9.81;
  ExpectMatchesKdl(TwoLinkArm(p), MakeChain(p, 0.0), p.gravity, 12);
}

TEST(TwoLinkArm, PerturbedModelMatchesKdlWithTipMass) {
  const TwoLinkParameters p = TwoLinkParameters::Paper();
  PlantPerturbation perturbation;
  perturbation.payload_mass = 0.3;
  perturbation.inertia_scale = 1.2;
  const std::unique_ptr<ArmModel> perturbed = TwoLinkArm(p).Perturbed(perturbation);
  // The reference: link masses and inertias scaled, a separate point mass at the tip.
  TwoLinkParameters scaled = p;
  for (int i = 0; i < 2; ++i) {
    scaled.link_mass[i] *= 1.2;
    scaled.link_inertia[i] *= 1.2;
  }
  ExpectMatchesKdl(*perturbed, MakeChain(scaled, 0.3), p.gravity, 13);
}

}  // namespace
}  // namespace tstune
