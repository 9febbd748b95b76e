// The paper's law and its element-wise contrast (tstune/control/surface_law.h) for K
// gain sets at K states in one pass, one per SIMD lane: the lane-batched engine's law
// (issue 26). Each lane has its own gains; the branches (inside or outside the xi-ball,
// s = 0) are masks, so a lane takes exactly the branch the scalar law takes, and the
// other branch's values (at 0 a power of 1e97 or more: Highway's log(0) is -746.5, not
// -inf) never reach it.
//
// Structure of arrays for n joints, lane k being entry k of each block of K:
//   e, ed, qdd_ref     n K   tracking error [rad], its rate [rad/s], q_d'' [rad/s^2]
//   sw, sw_rate        n K   s_w(e) [rad/s] and s_w' [rad/s^2]
//   v, s               n K   the law's v [rad/s^2] and the surface s [rad/s]
// Gains: K values each (the switching coefficients k1, k2 from
// ComputeSwitchingCoefficients of the lane's gains). The arithmetic is SurfaceLaw's in its
// order, unfused, with Highway's exp and log (and pow as exp(a log x) for the element-wise
// law), the functions the scalar law calls (lane_math.h): each output the scalar law's to
// the bit for two joints, within a few ULP for more (Eigen's squaredNorm sums pairwise).
#pragma once

#include <cstddef>

namespace tstune {

struct SurfaceGainLanes {
  const double *zeta1, *varrho1, *p1, *g1;
  const double *zeta2, *varrho2, *p2, *g2;
  const double *xi, *k1, *k2;
};

void SurfaceLawLanes(bool time_synchronized, const SurfaceGainLanes& gains, int joints, std::size_t lanes,
                     const double* e, const double* ed, const double* qdd_ref, double* sw, double* sw_rate, double* v,
                     double* s);

}  // namespace tstune
