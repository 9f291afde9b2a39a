// The GGX (Trowbridge-Reitz) microfacet distribution: D, Smith's Lambda, and sampling with pdfs.
// Isotropic when alpha_x == alpha_y; alpha_x is the slope scale along the tangent (+x).
//
// GGX's alpha is not Beckmann's: both scale the slopes, but GGX's slope distribution
// P22(x, y) = 1 / (pi ax ay (1 + x^2/ax^2 + y^2/ay^2)^2) has no finite variance (its tail falls
// as slope^-4), where Beckmann's is a Gaussian of RMS slope alpha. At equal alpha the two peaks
// D(n) = 1 / (pi alpha^2) are equal and GGX has far longer tails; tests/brdf/ggx_test.cpp
// compares them.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/model.hpp"

namespace brdfkit {

/// GGX D(h), normalised: integral of D(m) (m.n) dm = 1. Walter et al. 2007, eq. 33; anisotropic
/// as in Heitz 2014, "Understanding the Masking-Shadowing Function", eq. 85:
///   D = 1 / (pi ax ay cos^4 (1 + tan^2 (cos^2 phi / ax^2 + sin^2 phi / ay^2))^2)
///     = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2)          (|h| = 1)
/// from the components, so that no 1 - cos^2 cancels near the normal. 0 below the horizon.
template <class T>
inline T ggx_d(const Vec3<T>& h, T alpha_x, T alpha_y) {
  using core::select;
  const T iax = T(1) / alpha_x, iay = T(1) / alpha_y;
  const T s = core::sqr(h.x * iax) + core::sqr(h.y * iay) + h.z * h.z;
  const auto up = h.z > T(0);
  const T d = (T(core::kInvPi) * iax * iay) / core::sqr(select(up, s, T(1)));
  return select(up, d, T(0));
}

/// GGX Smith Lambda, exact and closed-form (Heitz 2014, eq. 86):
///   Lambda(w) = (-1 + sqrt(1 + t)) / 2,   t = (ax^2 wx^2 + ay^2 wy^2) / wz^2 = (alpha tan)^2,
/// as the ratio s2 / (2 wz (wz + sqrt(wz^2 + s2))), s2 = ax^2 wx^2 + ay^2 wy^2: the same value
/// as t / (2 (1 + sqrt(1 + t))), with no cancellation near the normal and no division. wz is
/// taken at least sqrt(FLT_MIN) ~ 1.1e-19 (at and below the horizon Lambda is huge, G1 ~ 0;
/// smith_g1_of gives 0 there anyway).
template <class T>
inline LambdaRatio<T> ggx_lambda_ratio(const Vec3<T>& w, T alpha_x, T alpha_y) {
  const T s2 = core::sqr(alpha_x * w.x) + core::sqr(alpha_y * w.y);
  const T z = core::max(w.z, T(1.0842021724855044e-19));  // sqrt(FLT_MIN)
  return {s2, T(2) * z * (z + core::sqrt(z * z + s2))};
}
/// Lambda itself: FLT_MAX below the horizon.
template <class T>
inline T ggx_lambda(const Vec3<T>& w, T alpha_x, T alpha_y) {
  const LambdaRatio<T> r = ggx_lambda_ratio(w, alpha_x, alpha_y);
  return core::select(w.z > T(0), r.num / r.den, T(std::numeric_limits<float>::max()));
}

// ---------------------------------------------------------------------------------------------
// Sampling (double precision; used by the Monte Carlo checks, not by shaders).

/// Microfacet normal from D(h) (h.n): the slopes of the alpha = 1 distribution have the radial
/// CDF 1 - 1 / (1 + r^2), so r^2 = u1 / (1 - u1), phi = 2 pi u2; stretched by alpha_x, alpha_y
/// they follow the anisotropic P22 (GGX is shape-invariant).
inline Vec3<double> sample_ggx_d(const Vec2<double>& u, double alpha_x, double alpha_y) {
  const double r = std::sqrt(u.x / (1.0 - u.x));
  const double phi = 2.0 * core::kPi * u.y;
  const double sx = alpha_x * r * std::cos(phi), sy = alpha_y * r * std::sin(phi);
  return normal_from_slopes(sx, sy);
}

/// Density of sample_ggx_d per unit solid angle of h: D(h) h.z.
inline double ggx_d_sampling_pdf(const Vec3<double>& h, double alpha_x, double alpha_y) {
  return h.z > 0 ? ggx_d(h, alpha_x, alpha_y) * h.z : 0.0;
}

/// Visible-normal sampling: h drawn with density G1(wo, h) max(0, wo.h) D(h) / wo.z, G1 the
/// Smith masking of ggx_lambda. Heitz 2018, "Sampling the GGX Distribution of Visible Normals",
/// JCGT 7(4): stretch wo to the alpha = 1 configuration, sample the projected hemisphere (a
/// disk whose far half is squashed by (1 + wo_h.z) / 2), lift to the hemisphere, unstretch.
inline Vec3<double> sample_ggx_visible(const Vec3<double>& wo, const Vec2<double>& u,
                                       double alpha_x, double alpha_y) {
  // 1. stretch
  Vec3<double> vh(alpha_x * wo.x, alpha_y * wo.y, wo.z);
  vh /= std::sqrt(vh.x * vh.x + vh.y * vh.y + vh.z * vh.z);
  // 2. an orthonormal basis around vh (t1 horizontal)
  const double len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3<double> t1 =
      len2 > 0 ? Vec3<double>(-vh.y, vh.x, 0) / std::sqrt(len2) : Vec3<double>(1, 0, 0);
  const Vec3<double> t2(vh.y * t1.z - vh.z * t1.y, vh.z * t1.x - vh.x * t1.z,
                        vh.x * t1.y - vh.y * t1.x);
  // 3. a point of the disk, its far half squashed
  const double r = std::sqrt(u.x), phi = 2.0 * core::kPi * u.y;
  const double p1 = r * std::cos(phi);
  double p2 = r * std::sin(phi);
  const double s = 0.5 * (1.0 + vh.z);
  p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
  // 4. lift onto the hemisphere, 5. unstretch
  const double pz = std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2));
  const Vec3<double> nh = p1 * t1 + p2 * t2 + pz * vh;
  Vec3<double> ne(alpha_x * nh.x, alpha_y * nh.y, std::max(1e-300, nh.z));
  return ne / std::sqrt(ne.x * ne.x + ne.y * ne.y + ne.z * ne.z);
}

/// Density of sample_ggx_visible per unit solid angle of h: G1(wo, h) max(0, wo.h) D(h) / wo.z.
inline double ggx_visible_pdf(const Vec3<double>& wo, const Vec3<double>& h, double alpha_x,
                              double alpha_y) {
  return visible_normal_pdf(wo, h, ggx_d(h, alpha_x, alpha_y), ggx_lambda(wo, alpha_x, alpha_y));
}

// The table entry's bodies (model.hpp, Distribution::ggx), as overloads on its tag (as
// beckmann.hpp's). Its exact Lambda is closed form, a ratio in every type (its entry's
// rational_lambda is false: the reader refuses "rational" for it), so it has no two stages.
template <class T>
inline T d_term(Tag<Distribution::ggx>, const Lobe<T>& l, const Vec3<T>& h) {
  return ggx_d(h, l.alpha_x, l.alpha_y);
}
template <class T>
inline void update_derived_term(Tag<Distribution::ggx>, MaterialParams<T>&) {}
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_term(Tag<Distribution::ggx>, Tag<S>, const Lobe<T>& l,
                                        const Vec3<T>& w) {
  return ggx_lambda_ratio(w, l.alpha_x, l.alpha_y);
}
template <class T, SmithForm S>
inline T lambda_term(Tag<Distribution::ggx>, Tag<S>, const Lobe<T>& l, const Vec3<T>& w) {
  return ggx_lambda(w, l.alpha_x, l.alpha_y);
}
inline Vec3<double> sample_d(Tag<Distribution::ggx>, const Lobe<double>& l, const Vec2<double>& u) {
  return sample_ggx_d(u, l.alpha_x, l.alpha_y);
}
inline double d_pdf(Tag<Distribution::ggx>, const Lobe<double>& l, const Vec3<double>& h) {
  return ggx_d_sampling_pdf(h, l.alpha_x, l.alpha_y);
}
inline Vec3<double> sample_visible(Tag<Distribution::ggx>, const Lobe<double>& l,
                                   const Vec3<double>& wo, const Vec2<double>& u) {
  return sample_ggx_visible(wo, u, l.alpha_x, l.alpha_y);
}
inline double visible_pdf(Tag<Distribution::ggx>, const Lobe<double>& l, const Vec3<double>& wo,
                          const Vec3<double>& h) {
  return ggx_visible_pdf(wo, h, l.alpha_x, l.alpha_y);
}

}  // namespace brdfkit
