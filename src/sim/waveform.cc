#include "tstune/sim/waveform.h"

#include <cmath>

#include "tstune/enum_names.h"

namespace tstune {

namespace {
constexpr EnumName<WaveShape> kShapeNames[] = {{WaveShape::kSin, "sin"}, {WaveShape::kCos, "cos"}};
}  // namespace

const char* WaveShapeToString(WaveShape shape) { return NameOf(kShapeNames, shape); }

bool StringToWaveShape(const std::string& name, WaveShape* shape) { return ValueInto(kShapeNames, name, shape); }

void Waveform::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value) const {
  value = offset_;
  for (const SinusoidTerm& term : terms_) {
    const double arg = TermArgument(term, t);
    // Only the function the term uses (AddTermValue takes both, as the sampler holds both).
    value[term.channel] += term.amplitude * (term.shape == WaveShape::kSin ? std::sin(arg) : std::cos(arg));
  }
}

void Waveform::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first,
                        Eigen::Ref<Eigen::VectorXd> second) const {
  value = offset_;
  first.setZero();
  second.setZero();
  for (const SinusoidTerm& term : terms_) {
    const double arg = TermArgument(term, t);
    AddTermWithDerivatives(term, t, std::sin(arg), std::cos(arg), &value[term.channel], &first[term.channel],
                           &second[term.channel]);
  }
}

}  // namespace tstune
