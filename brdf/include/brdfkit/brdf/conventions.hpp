// brdfkit's conventions, stated once for every header in brdf/.
//
//  * Local shading frame: the normal is +z; the tangent (the direction of alpha_x for an
//    anisotropic material) is +x.
//  * wi points toward the light, wo toward the viewer; both are unit vectors pointing away
//    from the surface. f(wi, wo) is the BRDF itself: it excludes the cosine factor. It is 0
//    when either direction is at or below the horizon (these are reflection-only models).
//  * h = normalize(wi + wo) is the half vector; cos_d = wi.h = wo.h.
//  * Every microfacet distribution D is normalised so that the projected microfacet area is
//    one: integral over the hemisphere of D(m) (m.n) dm = 1.
//  * pdfs are per unit solid angle of the sampled direction.
//  * The width parameter is always called alpha: for Beckmann it is the RMS slope, for the
//    course notes' Gaussian it is m, in radians of theta_h. brdfkit has no "roughness".
//  * Colour is per channel: every colour quantity is an Rgb<T>.
//  * One body per term, templated on the scalar T (float, double, ceres::Jet): see scalar.hpp.
#pragma once

#include <cmath>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

/// Smith's Lambda as num / den (den >= 0, num >= 0), for the Lambdas that are ratios anyway
/// (GGX's, Beckmann's rational form): G1 = den / (den + num), and G of two directions over one
/// division (smith.hpp), where Lambda, then G1 or G, would take one each.
template <class T>
struct LambdaRatio {
  T num, den;
};

/// Geometry of one (wi, wo) pair in the local frame.
template <class T>
struct HalfVector {
  Vec3<T> h;            ///< unit half vector; (0, 0, 1) when the pair is not valid
  T cos_i;              ///< n.wi
  T cos_o;              ///< n.wo
  T cos_d;              ///< wi.h = wo.h
  core::Mask<T> valid;  ///< both directions strictly above the horizon
};

/// Half vector and cosines. Both directions above the horizon make |wi + wo| >= cos_i + cos_o
/// > 0, so the normalisation is safe whenever the pair is valid.
template <class T>
inline HalfVector<T> half_vector(const Vec3<T>& wi, const Vec3<T>& wo) {
  using core::select;
  HalfVector<T> g;
  g.cos_i = wi.z;
  g.cos_o = wo.z;
  g.valid = core::both_positive(wi.z, wo.z);
  const Vec3<T> s = wi + wo;
  const T len2 = s.x * s.x + s.y * s.y + s.z * s.z;
  const T len = core::sqrt(select(g.valid, len2, T(1)));  // one square root for h and cos_d
  const T inv = T(1) / len;
  g.h = Vec3<T>(select(g.valid, s.x * inv, T(0)), select(g.valid, s.y * inv, T(0)),
                select(g.valid, s.z * inv, T(1)));
  // wi.h = wo.h = |wi + wo| / 2 for unit vectors. Taking it from |wi + wo| rather than from one
  // of the two dot products makes every term symmetric in (wi, wo) bit for bit, so f is exactly
  // reciprocal in floating point too (the dot products differ by rounding, which near grazing
  // is 1e-11 relative).
  g.cos_d = select(g.valid, T(0.5) * len, T(0));
  return g;
}

/// A reflection pair by its unnormalised half vector s = wi + wo (h = s / |s|): what the sum
/// forms of a D and a G read (a distribution's d_of_sum_term, a masking's g_of_sum_term), which
/// write their term from |s|^2 and sz^2 without normalising h. Two divisions that depend only on
/// the inputs, u and inv_cos, instead of the general path's chain of four (1 / |s|, the D's
/// 1 / hz^2, the G's 1 / (h.wo), then the denominator), and the square root only for cos_d: the
/// scalar path is latency-bound and the batch kernel divider-bound. cos_i cos_o is floored at
/// the smallest normal number of T (a denormal product would make inv_cos infinite).
template <class T>
struct HalfSum {
  T sx, sy, sz;         ///< s = wi + wo
  T sz2, len2;          ///< sz^2 and |s|^2
  T u;                  ///< 1 / (sz^2 |s|^2); 1 when invalid
  T inv_cos;            ///< 1 / (cos_i cos_o); 1 when invalid
  T cos_d;              ///< wi.h = |s| / 2 (unit vectors); 0 when invalid
  T cos_min;            ///< min(cos_i, cos_o)
  core::Mask<T> valid;  ///< both directions strictly above the horizon
};
template <class T>
inline HalfSum<T> half_sum(const Vec3<T>& wi, const Vec3<T>& wo) {
  using core::select;
  HalfSum<T> s;
  const T iz = wi.z, oz = wo.z;
  s.valid = core::both_positive(iz, oz);
  s.sx = wi.x + wo.x;
  s.sy = wi.y + wo.y;
  s.sz = iz + oz;
  s.sz2 = s.sz * s.sz;
  s.len2 = s.sx * s.sx + s.sy * s.sy + s.sz2;
  s.u = T(1) / select(s.valid, s.sz2 * s.len2, T(1));
  s.inv_cos = T(1) / select(s.valid, core::max(iz * oz, core::smallest_normal<T>()), T(1));
  s.cos_d = select(s.valid, T(0.5) * core::sqrt(select(s.valid, s.len2, T(1))), T(0));
  s.cos_min = core::min(iz, oz);
  return s;
}

/// Unit direction from spherical angles (theta from +z, phi from +x toward +y).
template <class T>
inline Vec3<T> spherical_direction(T theta, T phi) {
  const T s = core::sin(theta);
  return {s * core::cos(phi), s * core::sin(phi), core::cos(theta)};
}

/// Mirror reflection of w about the unit vector h.
template <class T>
inline Vec3<T> reflect_about(const Vec3<T>& w, const Vec3<T>& h) {
  const T d = w.x * h.x + w.y * h.y + w.z * h.z;
  return h * (T(2) * d) - w;
}

/// Rotation about the normal by angle phi.
template <class T>
inline Vec3<T> rotate_about_normal(const Vec3<T>& w, T phi) {
  const T c = core::cos(phi), s = core::sin(phi);
  return {c * w.x - s * w.y, s * w.x + c * w.y, w.z};
}

/// The unit microfacet normal of slopes (sx, sy): (-sx, -sy, 1) normalised. Shared by the
/// samplers of every distribution, which draw slopes.
inline Vec3<double> normal_from_slopes(double sx, double sy) {
  const double inv = 1.0 / std::sqrt(1.0 + sx * sx + sy * sy);
  return {-sx * inv, -sy * inv, inv};
}

/// Density per unit solid angle of h for visible-normal sampling from wo: G1(wo, h) max(0, wo.h)
/// D(h) / wo.z, with G1 = 1 / (1 + Lambda(wo)) (Heitz 2014, eq. 15 and 43); 0 where wo, h or
/// their product is not positive. d and lambda are the distribution's D(h) and Lambda(wo).
inline double visible_normal_pdf(const Vec3<double>& wo, const Vec3<double>& h, double d,
                                 double lambda) {
  const double oh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  if (!(wo.z > 0) || !(oh > 0) || !(h.z > 0)) return 0;
  return oh * d / ((1.0 + lambda) * wo.z);
}

}  // namespace brdfkit
