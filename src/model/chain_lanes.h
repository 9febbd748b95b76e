// A serial chain's M(q), C(q, q') q' and G(q) (chain_dynamics.h) at K states in one
// pass, one state per SIMD lane: the lane-batched engine's model of a URDF arm (issue 26).
//
// Structure of arrays for n joints, lane k being entry k of each block of K:
//   q, qd              n K     joint j's K values at j K [rad] or [m], [rad/s] or [m/s]
//   mass               n n K   M(r, c) at (r n + c) K [kg m^2] (symmetric, both halves)
//   coriolis_times_qd  n K     C(q, q') q' [N m] or [N]
//   gravity            n K     G(q)
// The same recursions as ChainDynamics (CRBA, RNEA, the composite inertias' gravity), on
// Highway vectors rather than Eigen's (Eigen's templates are compiled outside Highway's
// per-target code, so its scalar cannot be a SIMD vector under run-time dispatch); every
// product and sum in the order Eigen's fixed-size expressions take, unfused
// (-ffp-contract=off), with the sin and cos ChainArm calls (lane_math.h): each entry
// within a few ULP of ChainArm's, whose Eigen products sum some terms in another order
// (not yet the same bits). A lane's result depends on its own state only.
#pragma once

#include <cstddef>

#include "model/chain_dynamics.h"

namespace tstune {

void ChainDynamicsLanes(const ChainConstants& chain, std::size_t lanes, const double* q, const double* qd, double* mass,
                        double* coriolis_times_qd, double* gravity);

}  // namespace tstune
