// Exact Fresnel reflectance of a smooth dielectric interface, unpolarised light.
//
// Convention (shared by every fresnel/ header): cos_theta_i is the cosine between the direction
// light travels *from* (pointing away from the surface) and the normal; the normal points into
// the outer medium; eta = n_inner / n_outer. A negative cos_theta_i means the light arrives from
// the inner side: the functions then use 1/eta and |cos_theta_i|, so one call is valid from
// either side, total internal reflection included.
#pragma once

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

/// Exact dielectric Fresnel in the cosine ("g") form.
/// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 22;
/// the form Cook & Torrance 1982 use:
///   F = 1/2 (g - c)^2 / (g + c)^2 (1 + (c (g + c) - 1)^2 / (c (g - c) + 1)^2).
/// Written so that it stays accurate as eta -> 1 and at grazing incidence: with s = g + c,
/// g - c = (eta^2 - 1) / s, which does not cancel, and c (g - c) + 1 = (c eta^2 + g) / s, a sum
/// of positive terms. Put over one denominator,
///   F = 1/2 (eta^2 - 1)^2 (u^2 + (c s - 1)^2 s^2) / (s^4 u^2),  u = c eta^2 + g:
/// one division (the batch evaluator's Fresnel loops are bound by divisions).
/// \return reflectance in [0, 1]; 1 under total internal reflection.
template <class T>
inline T fresnel_dielectric(T cos_theta_i, T eta) {
  using core::select;
  const auto inside = cos_theta_i < T(0);
  const T c = core::min(select(inside, -cos_theta_i, cos_theta_i), T(1));
  const T e = select(inside, T(1) / eta, eta);
  const T e2 = e * e;
  const T e2m1 = (e - T(1)) * (e + T(1));
  const T g2 = e2m1 + c * c;
  const auto tir = g2 < T(0);
  const T g = core::safe_sqrt(g2);
  const T s = g + c;       // 0 only for eta == 1 at grazing, where there is no interface
  const T u = c * e2 + g;  // = s (c (g - c) + 1), 0 exactly when s is
  const T s2 = s * s;
  const T den = s2 * s2 * u * u;
  const auto interface = den > T(0);
  const T num = e2m1 * e2m1 * (u * u + core::sqr(c * s - T(1)) * s2);
  const T f = T(0.5) * num / select(interface, den, T(1));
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
