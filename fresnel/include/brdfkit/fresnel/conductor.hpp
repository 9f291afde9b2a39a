// Exact Fresnel reflectance of a conductor with complex index eta + i k, unpolarised light,
// in real arithmetic (a std::complex version is ~60x slower; performance.md §3).
#pragma once

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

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
/// Two square roots and two divisions (the batch evaluator's conductor variants spend most of
/// their time in them): F = Rs_num (Rp_den + Rp_num) / (2 Rs_den Rp_den), one division for Rs
/// and Rp.
template <class T>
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
  const T small = select(big > T(0), ek * ek / select(big > T(0), big, T(1)), T(0));
  const T a2 = select(re_pos, big, small);
  const T b2 = select(re_pos, small, big);
  const T a = core::safe_sqrt(a2);  // a = 0 under total internal reflection (k = 0, eta < 1)
  const T rs_num = core::sqr(a - c) + b2;
  const T rs_den = core::sqr(a + c) + b2;
  const T ac = a * c;
  const T rp_num = core::sqr(ac - s2) + b2 * c2;
  const T rp_den = core::sqr(ac + s2) + b2 * c2;
  // Both denominators vanish only for eta = 1, k = 0 at grazing: no interface, F = 0.
  const T den = rs_den * rp_den;
  const auto ok = den > T(0);
  return select(ok, T(0.5) * rs_num * (rp_den + rp_num) / select(ok, den, T(1)), T(0));
}

/// Per-channel version.
template <class T>
inline Rgb<T> fresnel_conductor(T cos_theta_i, const Rgb<T>& eta, const Rgb<T>& k) {
  return {fresnel_conductor(cos_theta_i, eta.x, k.x), fresnel_conductor(cos_theta_i, eta.y, k.y),
          fresnel_conductor(cos_theta_i, eta.z, k.z)};
}

/// Reflectance at normal incidence, ((eta-1)^2 + k^2) / ((eta+1)^2 + k^2).
template <class T>
inline T conductor_f0(T eta, T k) {
  return (core::sqr(eta - T(1)) + k * k) / (core::sqr(eta + T(1)) + k * k);
}

}  // namespace brdfkit
