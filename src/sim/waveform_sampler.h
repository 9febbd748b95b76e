// Fast evaluation of a Waveform at the times an integrator asks for: the uniform grid
// t_k = k * spacing (RK4 with step h asks for t = k h/2).
//
// Each term's phasor exp(i arg(t_k)) is advanced to the next grid point by one complex
// multiplication instead of a sin and a cos: arg(t_k+1) - arg(t_k) = omega spacing +
// chirp spacing^2 (2k + 1), so the increment is itself a phasor that turns by the constant
// exp(i 2 chirp spacing^2). Every kAnchorInterval points the phasors are re-anchored
// exactly (sin and cos), so rounding cannot accumulate past 63 rotations: values stay
// within twice the error of Waveform::Evaluate's own rounded argument (bounded in
// waveform_test). A value depends on k alone, never on the order of the calls: every
// point is reached by rotating forward from its interval's anchor. Times off the grid
// are evaluated exactly.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "tstune/sim/waveform.h"

namespace tstune {

class WaveformSampler {
 public:
  static constexpr long kAnchorInterval = 64;

  // No grid: every time is evaluated exactly (by the waveform).
  WaveformSampler() = default;
  // spacing [s] > 0: the grid. Allocates per-term state once; Evaluate does not allocate.
  WaveformSampler(Waveform waveform, double spacing);

  const Waveform& waveform() const { return waveform_; }
  double spacing() const { return spacing_; }

  // value (n) at time t [s].
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value);
  // value, first and second time derivatives (n each) at time t [s].
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first,
                Eigen::Ref<Eigen::VectorXd> second);

 private:
  struct Phasor {
    double cos_arg = 1.0, sin_arg = 0.0;    // exp(i arg(t_k))
    double cos_step = 1.0, sin_step = 0.0;  // exp(i (arg(t_k+1) - arg(t_k)))
    double cos_turn = 1.0, sin_turn = 0.0;  // exp(i 2 chirp spacing^2): how the step turns
  };

  // Whether t is the grid point *k exactly.
  bool OnGrid(double t, long* k) const;
  // Brings the phasors to grid point k.
  void MoveTo(long k);
  void Anchor(long k);  // exact phasors at k
  void Rotate();        // from index_ to index_ + 1

  Waveform waveform_;
  double spacing_ = 0.0;
  std::vector<Phasor> phasors_;  // one per term of waveform_
  long index_ = -1;              // grid point of phasors_; -1: none yet
};

}  // namespace tstune
