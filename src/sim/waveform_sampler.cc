#include "sim/waveform_sampler.h"

#include <cmath>

namespace tstune {

WaveformSampler::WaveformSampler(Waveform waveform, double spacing)
    : waveform_(std::move(waveform)), spacing_(spacing), phasors_(waveform_.terms().size()) {}

bool WaveformSampler::OnGrid(double t, long* k) const {
  if (index_ >= 0) {  // what an integrator asks for: the next point or the same one again
    if (static_cast<double>(index_ + 1) * spacing_ == t) {
      *k = index_ + 1;
      return true;
    }
    if (static_cast<double>(index_) * spacing_ == t) {
      *k = index_;
      return true;
    }
  }
  if (!(spacing_ > 0.0) || !(t >= 0.0)) return false;
  const double index = std::nearbyint(t / spacing_);
  if (!(index < 1e15)) return false;
  *k = static_cast<long>(index);
  return static_cast<double>(*k) * spacing_ == t;
}

void WaveformSampler::Anchor(long k) {
  const double t = static_cast<double>(k) * spacing_;
  const std::vector<SinusoidTerm>& terms = waveform_.terms();
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const SinusoidTerm& term = terms[i];
    Phasor& p = phasors_[i];
    // The same argument as Waveform::Evaluate, so an anchor point matches it to the bit.
    const double arg = TermArgument(term, t);
    p.sin_arg = std::sin(arg);
    p.cos_arg = std::cos(arg);
    // The increment to k + 1 without the cancellation of arg(k + 1) - arg(k).
    const double step = spacing_ * (term.omega + term.chirp * spacing_ * static_cast<double>(2 * k + 1));
    p.sin_step = std::sin(step);
    p.cos_step = std::cos(step);
    const double turn = 2.0 * term.chirp * spacing_ * spacing_;
    p.sin_turn = std::sin(turn);
    p.cos_turn = std::cos(turn);
  }
  index_ = k;
}

void WaveformSampler::Rotate() {
  const std::vector<SinusoidTerm>& terms = waveform_.terms();
  for (std::size_t i = 0; i < terms.size(); ++i) {
    Phasor& p = phasors_[i];
    const double c = p.cos_arg * p.cos_step - p.sin_arg * p.sin_step;
    const double s = p.cos_arg * p.sin_step + p.sin_arg * p.cos_step;
    p.cos_arg = c;
    p.sin_arg = s;
    if (terms[i].chirp != 0.0) {
      const double cs = p.cos_step * p.cos_turn - p.sin_step * p.sin_turn;
      const double ss = p.cos_step * p.sin_turn + p.sin_step * p.cos_turn;
      p.cos_step = cs;
      p.sin_step = ss;
    }
  }
  ++index_;
}

void WaveformSampler::MoveTo(long k) {
  if (k == index_) return;
  const long anchor = k - k % kAnchorInterval;
  // Every path to k rotates from the same anchor, so going on from index_ when it lies
  // between them gives the same bits as starting over (and strided calls stay cheap).
  if (!(index_ >= anchor && index_ < k)) Anchor(anchor);
  while (index_ < k) Rotate();
}

void WaveformSampler::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value) {
  long k = 0;
  if (!OnGrid(t, &k)) {
    waveform_.Evaluate(t, value);
    return;
  }
  MoveTo(k);
  const Eigen::VectorXd& offset = waveform_.offset();
  for (Eigen::Index i = 0; i < offset.size(); ++i) value[i] = offset[i];  // no memset call for n = 2
  const std::vector<SinusoidTerm>& terms = waveform_.terms();
  for (std::size_t i = 0; i < terms.size(); ++i) {
    AddTermValue(terms[i], phasors_[i].sin_arg, phasors_[i].cos_arg, &value[terms[i].channel]);
  }
}

void WaveformSampler::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first,
                               Eigen::Ref<Eigen::VectorXd> second) {
  long k = 0;
  if (!OnGrid(t, &k)) {
    waveform_.Evaluate(t, value, first, second);
    return;
  }
  MoveTo(k);
  const Eigen::VectorXd& offset = waveform_.offset();
  for (Eigen::Index i = 0; i < offset.size(); ++i) {  // plain loops: no memset calls for n = 2
    value[i] = offset[i];
    first[i] = 0.0;
    second[i] = 0.0;
  }
  const std::vector<SinusoidTerm>& terms = waveform_.terms();
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const int channel = terms[i].channel;
    AddTermWithDerivatives(terms[i], t, phasors_[i].sin_arg, phasors_[i].cos_arg, &value[channel], &first[channel],
                           &second[channel]);
  }
}

}  // namespace tstune
