#include "tstune/model/two_link_arm.h"

#include <cmath>

#include "tstune/model/lane_math.h"

namespace tstune {

TwoLinkParameters TwoLinkParameters::Paper() { return TwoLinkParameters{}; }

TwoLinkArm::TwoLinkArm(const TwoLinkParameters& parameters) : p_(parameters) {}

void TwoLinkArm::FillDynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              Eigen::Ref<Eigen::MatrixXd> mass, Eigen::Ref<Eigen::VectorXd> coriolis_times_qd,
                              Eigen::Ref<Eigen::VectorXd> gravity) const {
  const double m1 = p_.link_mass[0], m2 = p_.link_mass[1];
  const double l1 = p_.link_length[0];
  const double lc1 = p_.com_distance[0], lc2 = p_.com_distance[1];
  const double i1 = p_.link_inertia[0], i2 = p_.link_inertia[1];
  // The lanes' sin and cos (lane_math.h), so that both engines agree bit for bit.
  const double angles[2] = {q[0], q[1]};
  double s[2], c[2];
  lane_math::SinCos2(angles, s, c);
  const double s1 = s[0], c1 = c[0], s2 = s[1], c2 = c[1];
  const double c12 = c1 * c2 - s1 * s2;  // cos(q1 + q2) without a third call

  const double m22 = m2 * lc2 * lc2 + i2;
  const double m12 = m22 + m2 * l1 * lc2 * c2;
  mass(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
  mass(0, 1) = m12;
  mass(1, 0) = m12;
  mass(1, 1) = m22;

  // C q' with the entries of FillCoriolisMatrix's C, in the same order of operations.
  const double h = m2 * l1 * lc2 * s2;
  coriolis_times_qd[0] = (-h * qd[1]) * qd[0] + (-h * (qd[0] + qd[1])) * qd[1];
  coriolis_times_qd[1] = (h * qd[0]) * qd[0];

  const double g = p_.gravity;
  gravity[0] = (m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12;
  gravity[1] = m2 * lc2 * g * c12;
}

void TwoLinkArm::FillCoriolisMatrix(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::MatrixXd> c) const {
  const double h = p_.link_mass[1] * p_.link_length[0] * p_.com_distance[1] * std::sin(q[1]);
  c(0, 0) = -h * qd[1];
  c(0, 1) = -h * (qd[0] + qd[1]);
  c(1, 0) = h * qd[0];
  c(1, 1) = 0.0;
}

double TwoLinkArm::PotentialEnergy(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const double y1 = p_.com_distance[0] * std::sin(q[0]);
  const double y2 = p_.link_length[0] * std::sin(q[0]) + p_.com_distance[1] * std::sin(q[0] + q[1]);
  return p_.gravity * (p_.link_mass[0] * y1 + p_.link_mass[1] * y2);
}

std::unique_ptr<ArmModel> TwoLinkArm::Perturbed(const PlantPerturbation& perturbation) const {
  TwoLinkParameters p = p_;
  for (int i = 0; i < 2; ++i) {
    p.link_mass[i] *= perturbation.inertia_scale;
    p.link_inertia[i] *= perturbation.inertia_scale;
  }
  const double mp = perturbation.payload_mass;
  if (mp > 0.0) {
    // Lump the tip mass into link 2: new mass, centre of mass, and inertia about it
    // (parallel-axis theorem for both bodies).
    const double m2 = p.link_mass[1], lc2 = p.com_distance[1], l2 = p.link_length[1];
    const double m = m2 + mp;
    const double lc = (m2 * lc2 + mp * l2) / m;
    p.link_inertia[1] += m2 * (lc2 - lc) * (lc2 - lc) + mp * (l2 - lc) * (l2 - lc);
    p.link_mass[1] = m;
    p.com_distance[1] = lc;
  }
  return std::make_unique<TwoLinkArm>(p);
}

ArmDescription TwoLinkArm::Description() const {
  const auto pair = [](const std::array<double, 2>& v) { return Eigen::Vector2d(v[0], v[1]); };
  ArmDescription d;
  d.model = "two_link";
  d.vectors["link_mass"] = pair(p_.link_mass);
  d.vectors["link_length"] = pair(p_.link_length);
  d.vectors["com_distance"] = pair(p_.com_distance);
  d.vectors["link_inertia"] = pair(p_.link_inertia);
  d.numbers["gravity"] = p_.gravity;
  return d;
}

std::vector<JointInfo> TwoLinkArm::Joints() const {
  std::vector<JointInfo> joints(2);
  for (int i = 0; i < 2; ++i) {
    joints[i].name = std::to_string(i + 1);
    joints[i].type = "continuous";
    joints[i].body = "link" + std::to_string(i + 1);
    joints[i].body_mass = p_.link_mass[i];
  }
  return joints;
}

}  // namespace tstune
