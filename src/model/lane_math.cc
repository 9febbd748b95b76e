// Compiled once per SIMD target by Highway's foreach_target.h, which includes this file
// again for each; HWY_ONCE marks the part compiled once.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/model/lane_math.cc"
// Highway's re-inclusion needs this order.
// clang-format off
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
// clang-format on

#include "tstune/model/lane_math.h"

HWY_BEFORE_NAMESPACE();
namespace tstune::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One value in the first lane of a full vector of the target: the lanes' own code path,
// lane for lane (Highway's math is lane-wise).
using D = hn::ScalableTag<double>;

double SinOne(double x) { return hn::GetLane(hn::Sin(D(), hn::Set(D(), x))); }
double CosOne(double x) { return hn::GetLane(hn::Cos(D(), hn::Set(D(), x))); }
double ExpOne(double x) { return hn::GetLane(hn::Exp(D(), hn::Set(D(), x))); }
double LogOne(double x) { return hn::GetLane(hn::Log(D(), hn::Set(D(), x))); }
// Sine and cosine of two values in one call: lanes 0 and 1 of one vector, built and read
// in registers (through memory, a vector load of two scalar stores stalls).
void SinCosTwo(const double* x, double* s, double* c) {
  const D d;
#if HWY_TARGET == HWY_SCALAR
  for (int i = 0; i < 2; ++i) {
    const auto v = hn::Set(d, x[i]);
    s[i] = hn::GetLane(hn::Sin(d, v));
    c[i] = hn::GetLane(hn::Cos(d, v));
  }
#else
  const auto v = hn::InterleaveLower(d, hn::Set(d, x[0]), hn::Set(d, x[1]));
  const auto sines = hn::Sin(d, v), cosines = hn::Cos(d, v);
  s[0] = hn::GetLane(sines), s[1] = hn::ExtractLane(sines, 1);
  c[0] = hn::GetLane(cosines), c[1] = hn::ExtractLane(cosines, 1);
#endif
}
void SinCosOne(double x, double* s, double* c) {
  const D d;
  const auto v = hn::Set(d, x);
  *s = hn::GetLane(hn::Sin(d, v));
  *c = hn::GetLane(hn::Cos(d, v));
}
const char* TargetName() { return hwy::TargetName(HWY_TARGET); }
bool HasFma() { return (HWY_TARGET & (HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL)) != 0; }

}  // namespace tstune::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tstune::lane_math {

HWY_EXPORT(SinOne);
HWY_EXPORT(CosOne);
HWY_EXPORT(ExpOne);
HWY_EXPORT(LogOne);
HWY_EXPORT(SinCosTwo);
HWY_EXPORT(SinCosOne);
HWY_EXPORT(TargetName);
HWY_EXPORT(HasFma);

double Sin(double x) { return HWY_DYNAMIC_DISPATCH(SinOne)(x); }
double Cos(double x) { return HWY_DYNAMIC_DISPATCH(CosOne)(x); }
double Exp(double x) { return HWY_DYNAMIC_DISPATCH(ExpOne)(x); }
double Log(double x) { return HWY_DYNAMIC_DISPATCH(LogOne)(x); }
void SinCos2(const double x[2], double s[2], double c[2]) { HWY_DYNAMIC_DISPATCH(SinCosTwo)(x, s, c); }
void SinCos(double x, double* s, double* c) { HWY_DYNAMIC_DISPATCH(SinCosOne)(x, s, c); }
const char* Target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }
bool TargetHasFma() { return HWY_DYNAMIC_DISPATCH(HasFma)(); }

}  // namespace tstune::lane_math
#endif  // HWY_ONCE
