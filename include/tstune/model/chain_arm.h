// The dynamics of any serial chain (docs/equations.md#serial-chains): M(q) by the
// composite-rigid-body algorithm, C(q, q') q' + G(q) by the recursive Newton-Euler
// algorithm, with fixed-size storage for 2, 3, 6 and 7 joints and no allocation per call.
#pragma once

#include <memory>

#include "tstune/model/arm_model.h"
#include "tstune/model/serial_chain.h"

namespace tstune {

class ChainArm final : public ArmModel {
 public:
  // description: what Description() returns, the config's "arm" object that made this
  // chain (the URDF file as written, root, tip, gravity, digest).
  ChainArm(SerialChain chain, ArmDescription description);
  ~ChainArm() override;

  int dof() const override;
  void FillDynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    Eigen::Ref<Eigen::MatrixXd> mass, Eigen::Ref<Eigen::VectorXd> coriolis_times_qd,
                    Eigen::Ref<Eigen::VectorXd> gravity) const override;
  void FillCoriolisMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          Eigen::Ref<Eigen::MatrixXd> coriolis) const override;
  double PotentialEnergy(const Eigen::Ref<const Eigen::VectorXd>& q) const override;
  // Payload: a point mass at payload_offset in the tip frame, added to the last body.
  std::unique_ptr<ArmModel> Perturbed(const PlantPerturbation& perturbation) const override;
  ArmDescription Description() const override;
  std::vector<JointInfo> Joints() const override;

  const SerialChain& chain() const { return chain_; }

 private:
  // The description is shared with the perturbed copies, and handled in a file of its own
  // (chain_arm_description.cc): copying its maps here took GCC's inlining budget for this
  // file, and the dynamics' spatial products went out of line (+2 % instructions on ur5).
  struct Shared {};  // tags the private constructor, so that ChainArm(chain, {}) stays unambiguous
  ChainArm(SerialChain chain, std::shared_ptr<const ArmDescription> description, Shared);

  struct Impl;
  SerialChain chain_;
  std::shared_ptr<const ArmDescription> description_;
  std::unique_ptr<const Impl> impl_;  // precomputed spatial quantities
};

}  // namespace tstune
