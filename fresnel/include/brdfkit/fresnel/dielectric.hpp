// Exact Fresnel reflectance of a smooth dielectric interface, unpolarised light.
//
// Convention (shared by every fresnel/ header): cos_theta_i is the cosine between the direction
// light travels *from* (pointing away from the surface) and the normal; the normal points into
// the outer medium; eta = n_inner / n_outer. A negative cos_theta_i means the light arrives from
// the inner side: the functions then use 1/eta and |cos_theta_i|, so one call is valid from
// either side, total internal reflection included.
#pragma once

#include <limits>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

/// Exact dielectric Fresnel in the cosine ("g") form.
/// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 22;
/// the form Cook & Torrance 1982 use:
///   F = 1/2 a^2 (1 + b^2),  a = (g - c) / (g + c),  b = (c (g + c) - 1) / (c (g - c) + 1).
/// Written so that it stays accurate as eta -> 1 and at grazing incidence: with s = g + c,
/// g - c = (eta^2 - 1) / s, which does not cancel, and c (g - c) + 1 = u / s with
/// u = c eta^2 + g, a sum of positive terms. Over one denominator q = 1 / (s^2 u),
///   a = (eta^2 - 1) u q,  a b = (eta^2 - 1) (c s - 1) s q,  F = 1/2 (a^2 + (a b)^2):
/// one division (the batch evaluator's Fresnel loops are bound by divisions), and no product
/// beyond eta^4 (float: eta up to ~1e9).
/// \return reflectance in [0, 1]; 1 under total internal reflection.
template <class T>
inline T fresnel_dielectric(T cos_theta_i, T eta) {
  using core::select;
  const auto inside = cos_theta_i < T(0);
  const T c = core::min(select(inside, -cos_theta_i, cos_theta_i), T(1));
  const T e = select(inside, T(1) / eta, eta);
  const T e2m1 = (e - T(1)) * (e + T(1));
  const T g2 = e2m1 + c * c;
  const auto tir = g2 < T(0);
  const T g = core::safe_sqrt(g2);
  const T s = g + c;          // 0 only for eta == 1 at grazing, where there is no interface
  const T u = c * e * e + g;  // = s (c (g - c) + 1)
  const T s2u = s * s * u;
  // s^2 u < FLT_MIN only for eta == 1 (otherwise g >= sqrt(eta^2 - 1) keeps it far above), where
  // F = 0; its reciprocal could be inf there, and 0 inf is NaN
  const auto interface = s2u > T(std::numeric_limits<float>::min());
  const T q = T(1) / select(interface, s2u, T(1));
  const T a = e2m1 * u * q;
  const T ab = e2m1 * (c * s - T(1)) * s * q;
  const T f = T(0.5) * (a * a + ab * ab);
  return select(tir, T(1), select(interface, f, T(0)));
}

/// The course notes' form: F = 1/2 (sin^2(phi-theta)/sin^2(phi+theta) +
/// tan^2(phi-theta)/tan^2(phi+theta)), phi the angle of incidence and theta the angle of
/// refraction, with eta = sin(phi)/sin(theta). It is 0/0 at normal incidence, where its limit
/// ((eta-1)/(eta+1))^2 is returned. It needs four trigonometric calls and an asin, so the
/// models use fresnel_dielectric(); this one exists so that tests can show the two agree.
template <class T>
inline T fresnel_dielectric_sin_tan(T cos_theta_i, T eta) {
  using core::select;
  const auto inside = cos_theta_i < T(0);
  const T c = core::min(select(inside, -cos_theta_i, cos_theta_i), T(1));
  const T e = select(inside, T(1) / eta, eta);
  const T phi = core::acos(c);
  const T sin_t = core::sin(phi) / e;
  const auto tir = sin_t >= T(1);
  const T theta = core::asin(core::min(sin_t, T(1)));
  const auto normal = phi <= T(0);
  // Any finite stand-in angle keeps the unused branch free of 0/0.
  const T p = select(normal, T(0.5), phi);
  const T t = select(normal, T(0.25), theta);
  const T rs = core::sin(p - t) / core::sin(p + t);
  const T rp = core::tan(p - t) / core::tan(p + t);
  const T f = T(0.5) * (rs * rs + rp * rp);
  const T r0 = core::sqr((e - T(1)) / (e + T(1)));
  return select(tir, T(1), select(normal, r0, f));
}

/// Per-channel version: a different eta per R, G, B (the notes' chromatic aberration).
template <class T>
inline Rgb<T> fresnel_dielectric(T cos_theta_i, const Rgb<T>& eta) {
  return {fresnel_dielectric(cos_theta_i, eta.x), fresnel_dielectric(cos_theta_i, eta.y),
          fresnel_dielectric(cos_theta_i, eta.z)};
}

/// Cosine of the refracted direction (>= 0), or 0 under total internal reflection.
template <class T>
inline T refracted_cos(T cos_theta_i, T eta) {
  using core::select;
  const auto inside = cos_theta_i < T(0);
  const T c = core::min(select(inside, -cos_theta_i, cos_theta_i), T(1));
  const T e = select(inside, T(1) / eta, eta);
  // sin^2 theta_t = (1 - c^2) / e^2, with 1 - c^2 as (1 - c)(1 + c)
  const T sin2_t = (T(1) - c) * (T(1) + c) / (e * e);
  return core::safe_sqrt(T(1) - sin2_t);
}

}  // namespace brdfkit
