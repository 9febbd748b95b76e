#include "tstune/waveform.h"

#include <cmath>

namespace tstune {

const char* WaveShapeToString(WaveShape shape) { return shape == WaveShape::kSin ? "sin" : "cos"; }

bool StringToWaveShape(const std::string& name, WaveShape* shape) {
  if (name == "sin") { *shape = WaveShape::kSin; return true; }
  if (name == "cos") { *shape = WaveShape::kCos; return true; }
  return false;
}

void Waveform::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value) const {
  value = offset_;
  for (const SinusoidTerm& term : terms_) {
    const double arg = (term.omega + term.chirp * t) * t + term.phase;
    value[term.channel] +=
        term.amplitude * (term.shape == WaveShape::kSin ? std::sin(arg) : std::cos(arg));
  }
}

void Waveform::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value,
                        Eigen::Ref<Eigen::VectorXd> first,
                        Eigen::Ref<Eigen::VectorXd> second) const {
  value = offset_;
  first.setZero();
  second.setZero();
  for (const SinusoidTerm& term : terms_) {
    const double arg = (term.omega + term.chirp * t) * t + term.phase;
    const double rate = term.omega + 2.0 * term.chirp * t;  // d arg / dt
    const double s = std::sin(arg);
    const double c = std::cos(arg);
    // f = sin: f' = cos, f'' = -sin.  f = cos: f' = -sin, f'' = -cos.
    const double f = term.shape == WaveShape::kSin ? s : c;
    const double df = term.shape == WaveShape::kSin ? c : -s;
    const double a = term.amplitude;
    value[term.channel] += a * f;
    first[term.channel] += a * df * rate;
    second[term.channel] += a * (-f * rate * rate + df * 2.0 * term.chirp);
  }
}

}  // namespace tstune
