// The course notes' Gaussian microfacet distribution, D = k exp(-(theta_h / m)^2), theta_h the
// angle between n and h (Torrance & Sparrow 1967; Blinn 1977). brdfkit calls m "alpha".
#pragma once

#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/model.hpp"
#include "brdfkit/core/gauss_legendre.hpp"

namespace brdfkit {

/// theta_h = atan2(|n x h|, n.h): accurate near the normal, where acos(n.h) is not. Exactly
/// at the normal it returns 0 without taking sqrt(0), whose derivative a Jet cannot carry.
template <class T>
inline T theta_of(const Vec3<T>& h) {
  using core::select;
  const T s2 = h.x * h.x + h.y * h.y;
  const auto at_normal = !(s2 > T(0));
  return select(at_normal, T(0), core::atan2(core::sqrt(select(at_normal, T(1), s2)), h.z));
}

/// The k that makes the notes' D a distribution: 1 / (2 pi integral_0^{pi/2} exp(-(t/m)^2)
/// cos t sin t dt). Computed by Gauss-Legendre in s = t/m over [0, min(pi/(2m), 10)]
/// (exp(-100) is far below double precision), four 16-point panels: the integrand is smooth, so
/// this is exact to rounding for every m in [1e-4, 100]. Templated so a fit can differentiate k.
template <class T>
inline T gaussian_d_norm(T m) {
  using core::select;
  const T s_max = core::min(T(core::kPi / 2) / m, T(10));
  T integral = T(0);
  for (int p = 0; p < 4; ++p) {
    const T a = s_max * T(p / 4.0), b = s_max * T((p + 1) / 4.0);
    integral += core::gauss_legendre_integrate<16>(
        [&](const T& s) { return core::exp(-s * s) * core::sin(m * s) * core::cos(m * s); }, a, b);
  }
  return T(1) / (T(2 * core::kPi) * m * integral);
}

/// D(h) = k exp(-(theta_h / alpha)^2) for h above the horizon; k from gaussian_d_norm(alpha).
template <class T>
inline T gaussian_d(const Vec3<T>& h, T alpha, T k) {
  const T t = theta_of(h) / alpha;
  return core::select(h.z > T(0), k * core::exp(-t * t), T(0));
}

/// Microfacet normal for the Gaussian D: theta_h from the Rayleigh density
/// (2 t / alpha^2) exp(-(t / alpha)^2) truncated to [0, pi/2], phi uniform. Against D(h)(h.n)
/// the sampling weight D cos t / pdf = k pi alpha^2 c sin t cos t / t is bounded (by
/// k pi alpha^2 c), where a Beckmann proposal of the same alpha has an infinite-variance
/// weight: its tail exp(-tan^2 t / alpha^2) falls far faster than the Gaussian's.
inline Vec3<double> sample_gaussian_d(const Vec2<double>& u, double alpha) {
  const double c = -std::expm1(-core::sqr(0.5 * core::kPi / alpha));  // mass below pi/2
  const double t = alpha * std::sqrt(-std::log1p(-u.x * c));
  const double phi = 2.0 * core::kPi * u.y, st = std::sin(t);
  return {st * std::cos(phi), st * std::sin(phi), std::cos(t)};
}

/// Density of sample_gaussian_d per unit solid angle of h:
/// t exp(-(t / alpha)^2) / (pi alpha^2 c sin t), with t / sin t -> 1 at the normal.
inline double gaussian_d_sampling_pdf(const Vec3<double>& h, double alpha) {
  if (!(h.z > 0)) return 0;
  const double s = std::sqrt(h.x * h.x + h.y * h.y);
  const double t = std::atan2(s, h.z);
  const double c = -std::expm1(-core::sqr(0.5 * core::kPi / alpha));
  const double ratio = s > 0 ? t / s : 1.0;  // |h| = 1: sin t = s
  return ratio * std::exp(-core::sqr(t / alpha)) / (core::kPi * alpha * alpha * c);
}

// The table entry's bodies (model.hpp, Distribution::gaussian), as overloads on its tag (as
// beckmann.hpp's). It has no closed-form Lambda and no visible-normal sampler: it takes
// Beckmann's, an approximation of its masking (the white-furnace check measures how good; its
// entry's lambda_of names Beckmann, whose Lambda bodies accept it) and a proposal close to its
// visible normals (the pdf is that proposal's, so estimates stay unbiased; its entry's
// visible_normals is false, so D-sampling is its default).
template <class T>
inline T d_term(Tag<Distribution::gaussian>, const Lobe<T>& l, const Vec3<T>& h) {
  return gaussian_d(h, l.alpha_x, l.gaussian_k);
}
/// k from alpha (its entry's glsl_norm_from_alpha is the GLSL twin's).
template <class T>
inline void update_derived_term(Tag<Distribution::gaussian>, MaterialParams<T>& p) {
  p.gaussian_k = gaussian_d_norm(p.alpha_x);
}
inline Vec3<double> sample_d(Tag<Distribution::gaussian>, const Lobe<double>& l,
                             const Vec2<double>& u) {
  return sample_gaussian_d(u, l.alpha_x);
}
inline double d_pdf(Tag<Distribution::gaussian>, const Lobe<double>& l, const Vec3<double>& h) {
  return gaussian_d_sampling_pdf(h, l.alpha_x);
}
inline Vec3<double> sample_visible(Tag<Distribution::gaussian>, const Lobe<double>& l,
                                   const Vec3<double>& wo, const Vec2<double>& u) {
  return sample_beckmann_visible(wo, u, l.alpha_x, l.alpha_y);
}
inline double visible_pdf(Tag<Distribution::gaussian>, const Lobe<double>& l,
                          const Vec3<double>& wo, const Vec3<double>& h) {
  return beckmann_visible_pdf(wo, h, l.alpha_x, l.alpha_y);
}

}  // namespace brdfkit
