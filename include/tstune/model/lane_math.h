// The closed loop's elementary functions, one value at a time, computed by the same vector
// code as the batched engine's SIMD lanes (Google Highway's contrib/math, on the widest
// target this CPU runs): the scalar engine calls these, so that both engines give the same
// bits and a gain set's results do not depend on which one ran it (docs/performance.md,
// "One arithmetic for both engines"). On every target with fused multiply-add (AVX2 with
// FMA, AVX-512) the results are the same; on older CPUs they are another set
// (simulation_engine.h's ArithmeticClass names which).
//
// Accuracy (docs/performance.md, "vector math for the batched engine"): sin and cos within
// 2.1 ULP for |x| <= 39000, exp within 1 ULP, log within 0.75 ULP; log(0) is -746.5, not
// -inf, so callers keep their own x == 0 branch.
#pragma once

namespace tstune::lane_math {

double Sin(double x);
double Cos(double x);
double Exp(double x);
double Log(double x);  // x > 0
// Sine and cosine of x in one call, and of two values x[0], x[1] in one call.
void SinCos(double x, double* s, double* c);
void SinCos2(const double x[2], double s[2], double c[2]);

// x^p for x > 0 as the lanes compute it: exp(p log x).
inline double PowPositive(double x, double p) { return Exp(p * Log(x)); }

// The SIMD target these run on here ("AVX3", "AVX2", ...), and whether it fuses
// multiply-adds.
const char* Target();
bool TargetHasFma();

}  // namespace tstune::lane_math
