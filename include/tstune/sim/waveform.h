// An n-channel signal: per channel an offset plus a sum of (possibly chirped) sinusoids,
//   w_i(t) = offset_i + sum_k A_k f_k(omega_k t + chirp_k t^2 + phase_k),  f in {sin, cos},
// with exact first and second time derivatives. Used for the reference trajectory [rad]
// and the external disturbance [N m]; the paper's cos(0.04 t^2) is a term with chirp 0.04.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tstune {

enum class WaveShape { kSin, kCos };
const char* WaveShapeToString(WaveShape shape);
bool StringToWaveShape(const std::string& name, WaveShape* shape);

struct SinusoidTerm {
  int channel = 0;  // 0-based channel (joint) index
  WaveShape shape = WaveShape::kSin;
  double amplitude = 0.0;  // [unit of the signal]
  double omega = 0.0;      // [rad/s]
  double chirp = 0.0;      // [rad/s^2]
  double phase = 0.0;      // [rad]
};

// The argument omega t + chirp t^2 + phase [rad] of a term at time t [s].
inline double TermArgument(const SinusoidTerm& term, double t) {
  return (term.omega + term.chirp * t) * t + term.phase;
}

// Adds a term's value at t to *value, given the sine and cosine of its argument at t.
inline void AddTermValue(const SinusoidTerm& term, double sin_arg, double cos_arg, double* value) {
  *value += term.amplitude * (term.shape == WaveShape::kSin ? sin_arg : cos_arg);
}

// Adds a term's value and first and second time derivatives at t [s], given the sine and
// cosine of its argument at t.
inline void AddTermWithDerivatives(const SinusoidTerm& term, double t, double sin_arg, double cos_arg, double* value,
                                   double* first, double* second) {
  const double rate = term.omega + 2.0 * term.chirp * t;  // d arg / dt
  // f = sin: f' = cos, f'' = -sin.  f = cos: f' = -sin, f'' = -cos.
  const double f = term.shape == WaveShape::kSin ? sin_arg : cos_arg;
  const double df = term.shape == WaveShape::kSin ? cos_arg : -sin_arg;
  const double a = term.amplitude;
  *value += a * f;
  *first += a * df * rate;
  *second += a * (-f * rate * rate + df * 2.0 * term.chirp);
}

class Waveform {
 public:
  Waveform() = default;
  explicit Waveform(int channels) : offset_(Eigen::VectorXd::Zero(channels)) {}

  int channels() const { return static_cast<int>(offset_.size()); }
  Eigen::VectorXd& offset() { return offset_; }
  const Eigen::VectorXd& offset() const { return offset_; }
  std::vector<SinusoidTerm>& terms() { return terms_; }
  const std::vector<SinusoidTerm>& terms() const { return terms_; }

  // value (n) at time t [s].
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value) const;
  // value, first and second time derivatives (n each) at time t [s].
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first,
                Eigen::Ref<Eigen::VectorXd> second) const;

 private:
  Eigen::VectorXd offset_;
  std::vector<SinusoidTerm> terms_;
};

}  // namespace tstune
