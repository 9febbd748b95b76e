// The paper's two-link arm (tstune/model/two_link_arm.h) at K states in one pass: the
// first piece of the lane-batched engine (issue 26), one state per SIMD lane.
//
// Structure of arrays, lane k being entry k of each block of K:
//   q, qd              2 K   joint 1's K values [rad] or [rad/s], then joint 2's
//   mass               3 K   M11, M12 (= M21), M22 [kg m^2]
//   coriolis_times_qd  2 K   C(q, q') q' [N m]
//   gravity            2 K   G(q) [N m]
// The arithmetic is TwoLinkArm::FillDynamics's, operation for operation and unfused (the
// unit is compiled with -ffp-contract=off), and its sin and cos are the ones the scalar
// model calls (tstune/model/lane_math.h), so each entry is the scalar model's to the bit.
// A lane's result depends on its own state only: a K that is not a whole number of
// vectors is padded, never mixed.
#pragma once

#include <cstddef>

#include "tstune/model/two_link_arm.h"

namespace tstune {

void TwoLinkDynamicsLanes(const TwoLinkParameters& parameters, std::size_t lanes, const double* q, const double* qd,
                          double* mass, double* coriolis_times_qd, double* gravity);

// What the plant's forward dynamics needs besides the state, for both joints: the
// actuators' effectiveness and bias at the time (ActuatorFaults), the disturbance [N m],
// and the friction's coefficients (Friction: viscous [N m s/rad], Coulomb [N m], the
// smoothing velocity [rad/s]).
struct TwoLinkForces {
  double effectiveness[2], bias[2], disturbance[2];
  double viscous[2], coulomb[2], smoothing_velocity[2];
};

// Plant::Acceleration of the two-link arm for K lanes: qdd (2 K) [rad/s^2] =
// M^-1 (Omega tau + Delta - C q' - G - F(q') - tau_d) under torques tau (2 K) [N m],
// M^-1 by SmallLdltT<2>'s arithmetic; NaN where M is not positive definite (a non-finite
// state). Friction's tanh as Friction::Tanh writes it, on the same exp.
void TwoLinkAccelerationLanes(const TwoLinkParameters& parameters, const TwoLinkForces& forces, std::size_t lanes,
                              const double* q, const double* qd, const double* tau, double* qdd);

}  // namespace tstune
