// Schlick's approximation of Fresnel reflectance.
#pragma once

#include "brdfkit/core/scalar.hpp"
#include "brdfkit/fresnel/dielectric.hpp"

namespace brdfkit {

/// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 24:
/// F = f0 + (1 - f0)(1 - cos)^5. Which cosine is passed is the caller's choice: h.wi in a
/// microfacet BRDF (reciprocal), or the course notes' V.N (not reciprocal; see cook_torrance.hpp).
template <class T>
inline T fresnel_schlick(T cos_theta, T f0) {
  return f0 + (T(1) - f0) * core::one_minus_pow5(cos_theta);
}

template <class T>
inline Rgb<T> fresnel_schlick(T cos_theta, const Rgb<T>& f0) {
  const T w = core::one_minus_pow5(cos_theta);
  return f0 + (Rgb<T>(T(1)) - f0) * w;
}

/// Reflectance at normal incidence from the two refractive indices, as in the course notes:
/// f = ((1 - n1/n2) / (1 + n1/n2))^2.
/// The notes print the denominator as "1 + n1/n2)^2", with the opening parenthesis missing;
/// the square of the whole ratio is the correct formula (it is the normal-incidence limit of
/// fresnel_dielectric, which the tests check).
template <class T>
inline T schlick_f0_from_ior(T n1, T n2) {
  const T r = n1 / n2;
  return core::sqr((T(1) - r) / (T(1) + r));
}

/// Schlick with the same signature as fresnel_dielectric(cos_theta_i, eta), valid from either
/// side: inside the denser medium the approximation must use the refracted cosine (with the
/// incident one it reads 0.04 at the critical angle where the exact value is 0.89), and it is
/// 1 beyond the critical angle.
template <class T>
inline T fresnel_schlick_dielectric(T cos_theta_i, T eta) {
  using core::select;
  const auto inside = cos_theta_i < T(0);
  const T e = select(inside, T(1) / eta, eta);
  const T f0 = core::sqr((e - T(1)) / (e + T(1)));
  const T c_i = core::min(select(inside, -cos_theta_i, cos_theta_i), T(1));
  const T c_t = refracted_cos(cos_theta_i, eta);
  const T sin2_t = (T(1) - c_i) * (T(1) + c_i) / (e * e);
  const auto tir = sin2_t >= T(1);
  const T c = select(e < T(1), c_t, c_i);  // the cosine on the denser side
  return select(tir, T(1), fresnel_schlick(c, f0));
}

}  // namespace brdfkit
