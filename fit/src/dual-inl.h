// Dual<N>: a ceres::Jet<double, N> whose value and N derivatives are each a Pack<double>
// (core/lanes-inl.h), one Highway vector of samples. The term bodies take it as their scalar T,
// as they take a Jet (the scalar fitter) and a Pack (the batch evaluator), so the fitter's
// Jacobians run the same bodies on several samples at once (shape_lanes.cpp). The derivative
// rules are Ceres' (jet.h): the same formulas, lane by lane. Like a Pack it is a core::Lanes:
// comparisons compare the values and give the Pack's mask, and select() picks the value and
// every derivative of a lane together. Per-target include guard: see lanes-inl.h.
#if defined(BRDFKIT_FIT_DUAL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BRDFKIT_FIT_DUAL_INL_H_
#undef BRDFKIT_FIT_DUAL_INL_H_
#else
#define BRDFKIT_FIT_DUAL_INL_H_
#endif

#include <ceres/jet.h>
#include <hwy/highway.h>

#include "brdfkit/core/lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace brdfkit::HWY_NAMESPACE {

template <int N>
struct Dual {
  using P = Pack<double>;
  using lane_type = double;
  using mask_type = PackMask<double>;
  P a;     ///< the value
  P v[N];  ///< its derivatives

  Dual() = default;
  inline explicit Dual(double c) : a(c) {
    for (int k = 0; k < N; ++k) v[k] = P(0.0);
  }
  inline explicit Dual(P x) : a(x) {
    for (int k = 0; k < N; ++k) v[k] = P(0.0);
  }
  /// every lane the same Jet (a parameter: shape_lanes.cpp's term_params)
  inline explicit Dual(const ceres::Jet<double, N>& j) : a(j.a) {
    for (int k = 0; k < N; ++k) v[k] = P(j.v[k]);
  }

  /// value f(a) with derivative df: the chain rule, df * v
  inline Dual chain(P f, P df) const {
    Dual r;
    r.a = f;
    for (int k = 0; k < N; ++k) r.v[k] = df * v[k];
    return r;
  }

  static inline Dual select(mask_type c, const Dual& x, const Dual& y) {
    Dual r;
    r.a = P::select(c, x.a, y.a);
    for (int k = 0; k < N; ++k) r.v[k] = P::select(c, x.v[k], y.v[k]);
    return r;
  }
  // Ceres' fmin and fmax: the derivatives of the chosen argument
  static inline Dual min(const Dual& x, const Dual& y) { return select(y.a < x.a, y, x); }
  static inline Dual max(const Dual& x, const Dual& y) { return select(x.a < y.a, y, x); }
  static inline Dual exp_nonpositive(const Dual& x) {
    const P e = P::exp_nonpositive(x.a);
    return x.chain(e, e);
  }
};

template <int N>
inline Dual<N> operator+(const Dual<N>& x, const Dual<N>& y) {
  Dual<N> r;
  r.a = x.a + y.a;
  for (int k = 0; k < N; ++k) r.v[k] = x.v[k] + y.v[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& x, const Dual<N>& y) {
  Dual<N> r;
  r.a = x.a - y.a;
  for (int k = 0; k < N; ++k) r.v[k] = x.v[k] - y.v[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& x) {
  Dual<N> r;
  r.a = -x.a;
  for (int k = 0; k < N; ++k) r.v[k] = -x.v[k];
  return r;
}
template <int N>
inline Dual<N> operator*(const Dual<N>& x, const Dual<N>& y) {
  Dual<N> r;
  r.a = x.a * y.a;
  for (int k = 0; k < N; ++k) r.v[k] = x.a * y.v[k] + y.a * x.v[k];
  return r;
}
template <int N>
inline Dual<N> operator/(const Dual<N>& x, const Dual<N>& y) {
  // Ceres: a / b, (x.v - (a / b) y.v) / b
  const Pack<double> inv = Pack<double>(1.0) / y.a, q = x.a * inv;
  Dual<N> r;
  r.a = q;
  for (int k = 0; k < N; ++k) r.v[k] = (x.v[k] - q * y.v[k]) * inv;
  return r;
}
template <int N>
inline Dual<N>& operator+=(Dual<N>& x, const Dual<N>& y) {
  return x = x + y;
}
template <int N>
inline Dual<N>& operator-=(Dual<N>& x, const Dual<N>& y) {
  return x = x - y;
}
template <int N>
inline Dual<N>& operator*=(Dual<N>& x, const Dual<N>& y) {
  return x = x * y;
}
template <int N>
inline Dual<N>& operator/=(Dual<N>& x, const Dual<N>& y) {
  return x = x / y;
}
template <int N>
inline PackMask<double> operator<(const Dual<N>& x, const Dual<N>& y) {
  return x.a < y.a;
}
template <int N>
inline PackMask<double> operator>(const Dual<N>& x, const Dual<N>& y) {
  return x.a > y.a;
}
template <int N>
inline PackMask<double> operator<=(const Dual<N>& x, const Dual<N>& y) {
  return x.a <= y.a;
}
template <int N>
inline PackMask<double> operator>=(const Dual<N>& x, const Dual<N>& y) {
  return x.a >= y.a;
}
template <int N>
inline PackMask<double> operator==(const Dual<N>& x, const Dual<N>& y) {
  return x.a == y.a;
}
template <int N>
inline Dual<N> exp(const Dual<N>& x) {
  const Pack<double> e = exp(x.a);
  return x.chain(e, e);
}
template <int N>
inline Dual<N> sqrt(const Dual<N>& x) {
  const Pack<double> s = sqrt(x.a);
  return x.chain(s, Pack<double>(0.5) / s);
}
template <int N>
inline Dual<N> abs(const Dual<N>& x) {
  return Dual<N>::select(x.a < Pack<double>(0.0), -x, x);
}
template <int N>
inline Dual<N> erfc(const Dual<N>& x) {
  // d erfc(a) = -2 / sqrt(pi) exp(-a^2) da
  return x.chain(erfc(x.a), Pack<double>(-2.0 / core::kSqrtPi) * exp(-(x.a * x.a)));
}
/// erfc given e = exp(-a^2) (core::erfc_given_exp): the value from e, and its derivative
/// -2 / sqrt(pi) e da, without computing the exponential twice more
template <int N>
inline Dual<N> erfc_given_exp(const Dual<N>& x, const Dual<N>& e) {
  return x.chain(erfc_given_exp(x.a, e.a), Pack<double>(-2.0 / core::kSqrtPi) * e.a);
}
template <int N>
inline Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
  const Pack<double> inv = Pack<double>(1.0) / (x.a * x.a + y.a * y.a);
  Dual<N> r;
  r.a = atan2(y.a, x.a);
  for (int k = 0; k < N; ++k) r.v[k] = (x.a * y.v[k] - y.a * x.v[k]) * inv;
  return r;
}

}  // namespace brdfkit::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
