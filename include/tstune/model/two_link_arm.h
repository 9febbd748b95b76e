// The planar two-link arm of the paper (Table 1) in closed form (docs/equations.md#two-link-arm).
// Angles are measured from the horizontal; gravity acts along -y.
#pragma once

#include <array>

#include "tstune/model/arm_model.h"

namespace tstune {

struct TwoLinkParameters {
  std::array<double, 2> link_mass{2.0, 0.85};     // m_i [kg]
  std::array<double, 2> link_length{0.35, 0.31};  // l_i [m]
  // lc_i, joint to centre of mass [m] (project default l_i / 2)
  std::array<double, 2> com_distance{DefaultComDistance(link_length[0]), DefaultComDistance(link_length[1])};
  // I_i about the centre of mass [kg m^2] (project default m_i l_i^2 / 4)
  std::array<double, 2> link_inertia{DefaultInertia(link_mass[0], link_length[0]),
                                     DefaultInertia(link_mass[1], link_length[1])};
  double gravity = 9.81;  // [m/s^2]

  // The paper's arm with the project defaults lc_i = l_i / 2, I_i = m_i l_i^2 / 4.
  static TwoLinkParameters Paper();
  // What the paper leaves open (a uniform rod): centre of mass at mid-length, inertia m l^2 / 4.
  static constexpr double DefaultComDistance(double length) { return length / 2.0; }
  static constexpr double DefaultInertia(double mass, double length) { return mass * length * length / 4.0; }
};

class TwoLinkArm final : public ArmModel {
 public:
  explicit TwoLinkArm(const TwoLinkParameters& parameters);

  int dof() const override { return 2; }
  void FillDynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    Eigen::Ref<Eigen::MatrixXd> mass, Eigen::Ref<Eigen::VectorXd> coriolis_times_qd,
                    Eigen::Ref<Eigen::VectorXd> gravity) const override;
  void FillCoriolisMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          Eigen::Ref<Eigen::MatrixXd> coriolis) const override;
  double PotentialEnergy(const Eigen::Ref<const Eigen::VectorXd>& q) const override;
  std::unique_ptr<ArmModel> Perturbed(const PlantPerturbation& perturbation) const override;
  ArmDescription Description() const override;
  // Joints "1" and "2" (the paper's numbering): about z, no limits; bodies link1, link2.
  std::vector<JointInfo> Joints() const override;

  const TwoLinkParameters& parameters() const { return p_; }

 private:
  TwoLinkParameters p_;
};

}  // namespace tstune
