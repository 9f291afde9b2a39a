// Exact Fresnel reflectance of a conductor with complex index eta + i k, unpolarised light,
// in real arithmetic (a std::complex version is ~60x slower; performance.md §3).
#pragma once

#include <algorithm>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

/// How fresnel_conductor keeps float's range (only float and float lanes ask): `checked` tests
/// the lanes' terms and rescales a vector where one lane needs it; `proven` skips the test,
/// for a caller that checked conductor_in_float_range() for its eta and k.
enum class ConductorRange { checked, proven };

/// Whether fresnel_conductor's terms stay inside float's range at every angle for this eta
/// and k, without the rescaling (so ConductorRange::proven may be used). big (below) is at
/// least eta k (norm >= 2 eta k) and at least |t0| >= eta^2 - k^2 - 1, and at most
/// norm <= 2 (eta^2 + k^2) + 1: in [1e-8, 1e8] where this holds.
template <class S>
inline bool conductor_in_float_range(S eta, S k) {
  return eta > S(0) && k >= S(0) && std::max(eta * k, eta * eta - k * k - S(1)) >= S(1e-8) &&
         S(2) * (eta * eta + k * k) + S(1) <= S(1e8);
}
/// The same for all three channels (the batch evaluator decides per call, for all of them).
template <class S>
inline bool conductor_in_float_range(const Rgb<S>& eta, const Rgb<S>& k) {
  return conductor_in_float_range(eta.x, k.x) && conductor_in_float_range(eta.y, k.y) &&
         conductor_in_float_range(eta.z, k.z);
}

/// Exact conductor Fresnel, light arriving from the outer medium (cos_theta_i is clamped to
/// [0, 1]; a conductor is opaque, there is no inside). eta and k are relative to the outer
/// medium. With k = 0 it equals fresnel_dielectric(cos_theta_i, eta), TIR included.
///
/// With a + i b = sqrt(eta^2 - k^2 - sin^2 + 2 i eta k) (the complex cos_t times eta),
///   Rs = ((a - c)^2 + b^2) / ((a + c)^2 + b^2),
///   Rp = Rs ((a c - s^2)^2 + b^2 c^2) / ((a c + s^2)^2 + b^2 c^2),  F = (Rs + Rp) / 2.
/// The usual textbook form, a^2 = (|w| + Re w)/2 and b^2 = (|w| - Re w)/2, cancels in one of the
/// two; here the larger one comes from that formula and the other from a b = eta k.
/// Sums of squares replace the textbook's differences, so no step cancels.
/// Born & Wolf, "Principles of Optics", §14.2; the a, b form as in Lagarde 2013,
/// "Memo on Fresnel equations".
///
/// Two square roots and one division (the batch evaluator's conductor variants spend most of
/// their time in them): F = Rs_num (Rp_den + Rp_num) / (2 Rs_den Rp_den), one division for Rs
/// and Rp, and a and b^2 scaled so that neither needs one (below).
template <class T, ConductorRange R = ConductorRange::checked>
inline T fresnel_conductor(T cos_theta_i, T eta, T k) {
  using core::select;
  const T c = core::clamp(cos_theta_i, T(0), T(1));
  const T c2 = c * c;
  const T s2 = (T(1) - c) * (T(1) + c);
  const T t0 = eta * eta - k * k - s2;
  const T ek = eta * k;
  const T norm = core::sqrt(t0 * t0 + T(4) * ek * ek);  // a^2 + b^2
  const auto re_pos = t0 >= T(0);
  const T big = T(0.5) * (norm + select(re_pos, t0, -t0));  // a^2 if t0 >= 0, else b^2
  // Rs and Rp are ratios of quadratic forms in (a, b, c) and (a c, b c, s^2): scaling a, b and
  // the third by the same lam keeps them. With lam = sqrt(big) (a where t0 >= 0, else b) and
  // a b = eta k, lam a and lam b are big and eta k, or eta k and big: no division, where
  // b^2 = (eta k)^2 / big or a = eta k / b would take one. lam = 1 where big = 0 (a = b = 0).
  const T aek = select(ek >= T(0), ek, -ek);
  T lam = core::sqrt(select(big > T(0), big, T(1)));
  T la = select(re_pos, big, aek);  // lam a
  T lb = select(re_pos, aek, big);  // lam |b|
  if constexpr (core::narrow_range<T> && R == ConductorRange::checked) {
    // The denominator is lam^4 times (a + c)^2 + b^2 >= big and (a c + s^2)^2 + b^2 c^2 >=
    // big c^2 + s^4 >= 0.75 min(big, 1), each at most 4 big + 2: in float's range for big in
    // [1e-8, 1e8], with margins of 1e5 and more. Outside (|eta + i k| above ~1e4, or big near 0:
    // |eta + i k| below ~1e-7 at normal incidence, an eta < 1 with k ~ 0 near its critical
    // angle) a factor near 1 / lam brings the terms back to a and b's size; the whole vector
    // takes that branch.
    if (!core::all_of<T>(core::min(big - T(1e-8), T(1e8) - big) > T(0))) {
      const T r = core::rescale_rsqrt(select(big > T(0), big, T(1)));
      lam = lam * r;
      la = la * r;
      lb = lb * r;
    }
  }
  const T lb2 = lb * lb;
  const T lc = lam * c;
  const T rs_num = core::sqr(la - lc) + lb2;
  const T rs_den = core::sqr(la + lc) + lb2;
  const T lac = la * c, ls2 = lam * s2, lb2c2 = lb2 * c2;
  const T rp_num = core::sqr(lac - ls2) + lb2c2;
  const T rp_den = core::sqr(lac + ls2) + lb2c2;
  // Both denominators vanish only for eta = 1, k = 0 at grazing: no interface, F = 0.
  const T den = rs_den * rp_den;
  const auto ok = den > T(0);
  return select(ok, T(0.5) * rs_num * (rp_den + rp_num) / select(ok, den, T(1)), T(0));
}

/// Per-channel version.
template <class T, ConductorRange R = ConductorRange::checked>
inline Rgb<T> fresnel_conductor(T cos_theta_i, const Rgb<T>& eta, const Rgb<T>& k) {
  return {fresnel_conductor<T, R>(cos_theta_i, eta.x, k.x),
          fresnel_conductor<T, R>(cos_theta_i, eta.y, k.y),
          fresnel_conductor<T, R>(cos_theta_i, eta.z, k.z)};
}

/// Reflectance at normal incidence, ((eta-1)^2 + k^2) / ((eta+1)^2 + k^2).
template <class T>
inline T conductor_f0(T eta, T k) {
  return (core::sqr(eta - T(1)) + k * k) / (core::sqr(eta + T(1)) + k * k);
}

}  // namespace brdfkit
