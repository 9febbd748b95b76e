// Compiled once per SIMD target by Highway's foreach_target.h, which includes this file
// again for each; HWY_ONCE marks the part compiled once (two_link_lanes.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/model/two_link_lanes.cc"
// Highway's re-inclusion needs this order.
// clang-format off
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
// clang-format on

#include <algorithm>
#include <limits>

#include "model/two_link_lanes.h"

HWY_BEFORE_NAMESPACE();
namespace tstune::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The arm's constants, grouped as TwoLinkArm::FillDynamics's expressions group them
// (C++ evaluates a * b * c as (a * b) * c), so that every product is the scalar one.
struct Constants {
  double m2, m22, k, a, b, e, i1, i2, p, q;
  explicit Constants(const TwoLinkParameters& p_) {
    const double m1 = p_.link_mass[0];
    m2 = p_.link_mass[1];
    const double l1 = p_.link_length[0];
    const double lc1 = p_.com_distance[0], lc2 = p_.com_distance[1];
    i1 = p_.link_inertia[0];
    i2 = p_.link_inertia[1];
    m22 = m2 * lc2 * lc2 + i2;
    k = m2 * l1 * lc2;  // m12 = m22 + k c2; h = k s2
    a = m1 * lc1 * lc1;
    b = l1 * l1 + lc2 * lc2;
    e = 2.0 * l1 * lc2;  // M11 = ((a + m2 (b + e c2)) + i1) + i2
    p = (m1 * lc1 + m2 * l1) * p_.gravity;
    q = m2 * lc2 * p_.gravity;  // G1 = p c1 + q c12, G2 = q c12
  }
};

// One vector of lanes: the state at offset i of blocks of `stride` entries, the terms at
// offset o of blocks of `out_stride`.
template <class D>
HWY_INLINE void Vector(D d, const Constants& c, size_t i, size_t stride, const double* q, const double* qd,
                       double* mass, double* cqd, double* gravity, size_t o, size_t out_stride) {
  const auto q1 = hn::LoadU(d, q + i), q2 = hn::LoadU(d, q + stride + i);
  const auto qd1 = hn::LoadU(d, qd + i), qd2 = hn::LoadU(d, qd + stride + i);
  const auto s1 = hn::Sin(d, q1), c1 = hn::Cos(d, q1);
  const auto s2 = hn::Sin(d, q2), c2 = hn::Cos(d, q2);
  const auto c12 = hn::Sub(hn::Mul(c1, c2), hn::Mul(s1, s2));

  const auto m22 = hn::Set(d, c.m22);
  const auto m12 = hn::Add(m22, hn::Mul(hn::Set(d, c.k), c2));
  const auto inner = hn::Add(hn::Set(d, c.b), hn::Mul(hn::Set(d, c.e), c2));
  const auto m11 =
      hn::Add(hn::Add(hn::Add(hn::Set(d, c.a), hn::Mul(hn::Set(d, c.m2), inner)), hn::Set(d, c.i1)), hn::Set(d, c.i2));
  hn::StoreU(m11, d, mass + o);
  hn::StoreU(m12, d, mass + out_stride + o);
  hn::StoreU(m22, d, mass + 2 * out_stride + o);

  const auto h = hn::Mul(hn::Set(d, c.k), s2);
  const auto minus_h = hn::Neg(h);
  hn::StoreU(hn::Add(hn::Mul(hn::Mul(minus_h, qd2), qd1), hn::Mul(hn::Mul(minus_h, hn::Add(qd1, qd2)), qd2)), d,
             cqd + o);
  hn::StoreU(hn::Mul(hn::Mul(h, qd1), qd1), d, cqd + out_stride + o);

  const auto gravity2 = hn::Mul(hn::Set(d, c.q), c12);
  hn::StoreU(hn::Add(hn::Mul(hn::Set(d, c.p), c1), gravity2), d, gravity + o);
  hn::StoreU(gravity2, d, gravity + out_stride + o);
}

void TwoLinkLanes(const TwoLinkParameters& parameters, size_t lanes, const double* q, const double* qd, double* mass,
                  double* cqd, double* gravity) {
  const hn::ScalableTag<double> d;
  const size_t n = hn::Lanes(d);
  const Constants c(parameters);
  size_t i = 0;
  for (; i + n <= lanes; i += n) Vector(d, c, i, lanes, q, qd, mass, cqd, gravity, i, lanes);
  if (i == lanes) return;
  // The last lanes through a padded vector of their own: lane-wise operations, so the
  // padding cannot reach them.
  constexpr size_t kMax = HWY_MAX_BYTES / sizeof(double);  // the widest vector, 8 doubles
  double pq[2 * kMax] = {}, pqd[2 * kMax] = {}, pm[3 * kMax], pc[2 * kMax], pg[2 * kMax];
  const size_t left = lanes - i;
  for (int j = 0; j < 2; ++j) {
    std::copy_n(q + j * lanes + i, left, pq + j * n);
    std::copy_n(qd + j * lanes + i, left, pqd + j * n);
  }
  Vector(d, c, 0, n, pq, pqd, pm, pc, pg, 0, n);
  for (int j = 0; j < 3; ++j) std::copy_n(pm + j * n, left, mass + j * lanes + i);
  for (int j = 0; j < 2; ++j) {
    std::copy_n(pc + j * n, left, cqd + j * lanes + i);
    std::copy_n(pg + j * n, left, gravity + j * lanes + i);
  }
}

// Friction::Tanh: saturated beyond 20, else (1 - e) / (1 + e) with e = exp(-2 |x|), signed.
template <class D, class V>
HWY_INLINE V FrictionTanh(D d, V x) {
  const V m = hn::Abs(x);
  const V e = hn::Exp(d, hn::Mul(hn::Set(d, -2.0), m));
  const V one = hn::Set(d, 1.0);
  const V t = hn::IfThenElse(hn::Gt(m, hn::Set(d, 20.0)), one, hn::Div(hn::Sub(one, e), hn::Add(one, e)));
  return hn::CopySign(t, x);
}

template <class D>
HWY_INLINE void AccelerationVector(D d, const Constants& c, const TwoLinkForces& f, size_t i, size_t stride,
                                   const double* q, const double* qd, const double* tau, double* qdd) {
  constexpr size_t kMax = HWY_MAX_BYTES / sizeof(double);
  double mass[3 * kMax], cqd[2 * kMax], gravity[2 * kMax];  // this vector's terms
  const size_t n = hn::Lanes(d);
  Vector(d, c, i, stride, q, qd, mass, cqd, gravity, 0, n);
  auto rhs = [&](int j) {
    const auto rate = hn::LoadU(d, qd + j * stride + i);
    auto friction = hn::Mul(hn::Set(d, f.viscous[j]), rate);
    if (f.coulomb[j] != 0.0) {
      friction = hn::Add(friction, hn::Mul(hn::Set(d, f.coulomb[j]),
                                           FrictionTanh(d, hn::Div(rate, hn::Set(d, f.smoothing_velocity[j])))));
    }
    const auto drive =
        hn::Add(hn::Mul(hn::Set(d, f.effectiveness[j]), hn::LoadU(d, tau + j * stride + i)), hn::Set(d, f.bias[j]));
    return hn::Sub(hn::Sub(hn::Sub(hn::Sub(drive, hn::LoadU(d, cqd + j * n)), hn::LoadU(d, gravity + j * n)), friction),
                   hn::Set(d, f.disturbance[j]));
  };
  const auto b0 = rhs(0), b1 = rhs(1);
  // SmallLdltT<2>: pivots m11 and m22 - l10^2 m11, one division each.
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const auto m11 = hn::LoadU(d, mass), m12 = hn::LoadU(d, mass + n), m22 = hn::LoadU(d, mass + 2 * n);
  const auto inverse0 = hn::Div(one, m11);
  const auto l10 = hn::Mul(m12, inverse0);
  const auto pivot1 = hn::Sub(m22, hn::Mul(hn::Mul(l10, l10), m11));
  const auto inverse1 = hn::Div(one, pivot1);
  const auto y1 = hn::Sub(b1, hn::Mul(l10, b0));
  const auto x1 = hn::Mul(y1, inverse1);
  const auto x0 = hn::Sub(hn::Mul(b0, inverse0), hn::Mul(l10, x1));
  const auto definite = hn::And(hn::Gt(m11, zero), hn::Gt(pivot1, zero));
  const auto nan = hn::Set(d, std::numeric_limits<double>::quiet_NaN());
  hn::StoreU(hn::IfThenElse(definite, x0, nan), d, qdd + i);
  hn::StoreU(hn::IfThenElse(definite, x1, nan), d, qdd + stride + i);
}

void TwoLinkAcceleration(const TwoLinkParameters& parameters, const TwoLinkForces& forces, size_t lanes,
                         const double* q, const double* qd, const double* tau, double* qdd) {
  const hn::ScalableTag<double> d;
  const size_t n = hn::Lanes(d);
  const Constants c(parameters);
  size_t i = 0;
  for (; i + n <= lanes; i += n) AccelerationVector(d, c, forces, i, lanes, q, qd, tau, qdd);
  if (i == lanes) return;
  constexpr size_t kMax = HWY_MAX_BYTES / sizeof(double);
  double pq[2 * kMax] = {}, pqd[2 * kMax] = {}, ptau[2 * kMax] = {}, pqdd[2 * kMax];
  const size_t left = lanes - i;
  for (int j = 0; j < 2; ++j) {
    std::copy_n(q + j * lanes + i, left, pq + j * n);
    std::copy_n(qd + j * lanes + i, left, pqd + j * n);
    std::copy_n(tau + j * lanes + i, left, ptau + j * n);
  }
  AccelerationVector(d, c, forces, 0, n, pq, pqd, ptau, pqdd);
  for (int j = 0; j < 2; ++j) std::copy_n(pqdd + j * n, left, qdd + j * lanes + i);
}

}  // namespace tstune::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tstune {

HWY_EXPORT(TwoLinkLanes);
HWY_EXPORT(TwoLinkAcceleration);

void TwoLinkDynamicsLanes(const TwoLinkParameters& parameters, std::size_t lanes, const double* q, const double* qd,
                          double* mass, double* coriolis_times_qd, double* gravity) {
  HWY_DYNAMIC_DISPATCH(TwoLinkLanes)(parameters, lanes, q, qd, mass, coriolis_times_qd, gravity);
}

void TwoLinkAccelerationLanes(const TwoLinkParameters& parameters, const TwoLinkForces& forces, std::size_t lanes,
                              const double* q, const double* qd, const double* tau, double* qdd) {
  HWY_DYNAMIC_DISPATCH(TwoLinkAcceleration)(parameters, forces, lanes, q, qd, tau, qdd);
}

}  // namespace tstune
#endif  // HWY_ONCE
