// The paper's controller 1: an adaptive RBF neural-network law with a log barrier Lyapunov
// function on the tracking error, after He, Chen and Yin, "Adaptive neural network control
// of an uncertain robot with full-state constraints", IEEE Trans. Cybernetics 46(3), 2016,
// eqs. (8)-(9) and (17)-(19), mapped to the acceleration level
// (docs/equations.md#neural-network-with-a-barrier-lyapunov-function). Per joint i:
//   z1 = e,  alpha = qd' - k1 (kb^2 - z1^2) z1,  z2 = q' - alpha
//   v  = alpha' - k2 z2 - z1 / (kb^2 - z1^2) - W_i^T S(Z_i)
//   W_i' = adaptation (S(Z_i) z2 - sigma W_i)                  (sigma-modification)
// The network estimates what the nominal model leaves out of q'' (the source's estimates
// the whole torque). Z_i = (q_i, q_i', alpha_i, alpha_i') and S is a Gaussian on each
// vertex of {-1, 1}^4: the source's lattice, per joint (its one lattice on all joints has
// 2^(4n) nodes: 256 for two joints, 16.7 million for six). The barrier holds only while
// |e_i| < kb: past it v is NaN and the run ends as non-finite.
// State: the weights W (16 n) [rad/s^2], W(0) = 0.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "tstune/control/gains.h"
#include "tstune/control/law_signals.h"
#include "tstune/model/lane_math.h"

namespace tstune {

class NeuralBlfLaw {
 public:
  static constexpr int kInputs = 4;
  static constexpr int kNodes = 1 << kInputs;  // one per vertex of {-1, 1}^4
  static constexpr double kWidth = 2.0;        // b in exp(-|Z - c|^2 / (2 b^2)); the source gives none
  static int StateSize(int n) { return n * kNodes; }

  explicit NeuralBlfLaw(const Gains& gains)
      : k1_(gains["k1"]),
        k2_(gains["k2"]),
        adaptation_(gains["adaptation"]),
        sigma_(gains["sigma"]),
        kb_(gains["kb"]) {}

  // The basis S(Z) (kNodes) at the input Z (kInputs): node j's centre has coordinate k
  // equal to +1 where bit k of j is set and -1 where it is not.
  static void Basis(const double* z, double* basis) {
    // Separable: |Z - c|^2 is a sum over coordinates of (z_k -+ 1)^2.
    double plus[kInputs], minus[kInputs];
    for (int k = 0; k < kInputs; ++k) {
      plus[k] = lane_math::Exp(-(z[k] - 1.0) * (z[k] - 1.0) / (2.0 * kWidth * kWidth));
      minus[k] = lane_math::Exp(-(z[k] + 1.0) * (z[k] + 1.0) / (2.0 * kWidth * kWidth));
    }
    for (int j = 0; j < kNodes; ++j) {
      double product = 1.0;
      for (int k = 0; k < kInputs; ++k) product *= (j >> k) & 1 ? plus[k] : minus[k];
      basis[j] = product;
    }
  }

  template <class Vec>
  void Compute(const LawSignals<Vec>& in, const double* weights, const LawOutputs<Vec>& out) const {
    for (Eigen::Index i = 0; i < in.e.size(); ++i) {
      const double z1 = in.e[i];
      const double gap = kb_ * kb_ - z1 * z1;
      const double alpha = in.qd_ref[i] - k1_ * gap * z1;
      // d/dt [(kb^2 - z1^2) z1] = (kb^2 - 3 z1^2) z1'
      const double alpha_rate = in.qdd_ref[i] - k1_ * (kb_ * kb_ - 3.0 * z1 * z1) * in.ed[i];
      const double z2 = in.qd[i] - alpha;
      const double input[kInputs] = {in.q[i], in.qd[i], alpha, alpha_rate};
      double basis[kNodes];
      Basis(input, basis);
      const double* w = weights + i * kNodes;
      double* w_rate = out.state_rate + i * kNodes;
      double estimate = 0.0;
      for (int j = 0; j < kNodes; ++j) {
        estimate += w[j] * basis[j];
        w_rate[j] = adaptation_ * (basis[j] * z2 - sigma_ * w[j]);
      }
      const double barrier = gap > 0.0 ? z1 / gap : std::numeric_limits<double>::quiet_NaN();
      out.s[i] = z2;
      out.v[i] = alpha_rate - k2_ * z2 - barrier - estimate;
    }
  }

 private:
  // [1/(s rad^2)], [1/s], [1/s^2], [s], [rad]
  double k1_, k2_, adaptation_, sigma_, kb_;
};

}  // namespace tstune
