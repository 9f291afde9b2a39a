// Cook-Torrance assembled from separate terms, plus the Lambertian base:
//   f = kd / pi + ks D G F / (4 cos_i cos_o)        (Walter et al. 2007, eq. 20)
// or, as in the course notes, with pi in place of 4:
//   f = kd / pi + ks D G F / (pi cos_i cos_o)
// With D normalised (conventions.hpp), 4 is the energy-consistent constant: it is the Jacobian
// 1/(4 |wo.h|) of the reflection map. The pi form is 4/pi = 1.27x brighter and breaks energy
// conservation at low alpha with F = 1; `brdfkit check` shows it.
#pragma once

#include <limits>
#include <type_traits>

#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/gaussian.hpp"
#include "brdfkit/brdf/lambert.hpp"
#include "brdfkit/brdf/smith.hpp"
#include "brdfkit/brdf/v_cavity.hpp"
#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/dielectric.hpp"
#include "brdfkit/fresnel/schlick.hpp"

namespace brdfkit {

enum class Model { lambert, cook_torrance };
enum class Distribution { beckmann, gaussian };
enum class Masking { v_cavity, smith_separable, smith_correlated };
enum class FresnelType { none, dielectric, conductor, schlick };
/// Which cosine Schlick's formula sees. h_dot_wi is the microfacet (reciprocal) choice; the
/// course notes' n_dot_wo ("V.N") makes f(wi, wo) != f(wo, wi).
enum class SchlickCosine { h_dot_wi, n_dot_wo };
enum class Denominator { four, pi };

/// Every parameter of an analytic brdfkit material, templated on the scalar. An aggregate:
/// the same struct drives scalar evaluation, the batch kernels, fitting and GLSL export.
template <class T>
struct MaterialParams {
  Model model = Model::cook_torrance;
  Distribution distribution = Distribution::beckmann;
  Masking masking = Masking::smith_correlated;
  SmithForm smith_form = SmithForm::exact;
  FresnelType fresnel = FresnelType::dielectric;
  SchlickCosine schlick_cosine = SchlickCosine::h_dot_wi;
  Denominator denominator = Denominator::four;
  T alpha_x = T(0.1);   ///< Beckmann RMS slope along +x; the Gaussian's m
  T alpha_y = T(0.1);   ///< Beckmann RMS slope along +y; equal to alpha_x when isotropic
  T gaussian_k = T(0);  ///< normalisation of the Gaussian D; set by update_derived()
  Rgb<T> kd = Rgb<T>(T(0));
  Rgb<T> ks = Rgb<T>(T(1));
  Rgb<T> eta = Rgb<T>(T(1.5));  ///< dielectric or conductor index (relative to the outside)
  Rgb<T> k = Rgb<T>(T(0));      ///< conductor extinction
  Rgb<T> f0 = Rgb<T>(T(0.04));  ///< Schlick's reflectance at normal incidence

  bool isotropic() const { return alpha_x == alpha_y; }
};

/// The specular denominator's constant, 4 or pi (f = ks D G F / (c cos_i cos_o)), and its
/// inverse (0.25 or 1/pi rounded once to T): the one place the two forms are spelled.
template <class T>
inline T denominator_constant(Denominator d) {
  return d == Denominator::four ? T(4) : T(core::kPi);
}
template <class T>
inline T inverse_denominator_constant(Denominator d) {
  return d == Denominator::four ? T(0.25) : T(core::kInvPi);
}

/// Recomputes what depends on other parameters (the Gaussian's k). Call after changing alpha.
template <class T>
inline void update_derived(MaterialParams<T>& p) {
  if (p.distribution == Distribution::gaussian) p.gaussian_k = gaussian_d_norm(p.alpha_x);
}

/// The same material in another scalar type (double -> float for shaders, -> Jet for fits).
template <class U, class T>
inline MaterialParams<U> cast_params(const MaterialParams<T>& p) {
  auto c = [](const Rgb<T>& v) { return Rgb<U>(U(v.x), U(v.y), U(v.z)); };
  MaterialParams<U> q;
  q.model = p.model;
  q.distribution = p.distribution;
  q.masking = p.masking;
  q.smith_form = p.smith_form;
  q.fresnel = p.fresnel;
  q.schlick_cosine = p.schlick_cosine;
  q.denominator = p.denominator;
  q.alpha_x = U(p.alpha_x);
  q.alpha_y = U(p.alpha_y);
  q.gaussian_k = U(p.gaussian_k);
  q.kd = c(p.kd);
  q.ks = c(p.ks);
  q.eta = c(p.eta);
  q.k = c(p.k);
  q.f0 = c(p.f0);
  return q;
}

/// The microfacet distribution the material selects.
template <class T>
inline T microfacet_d(const MaterialParams<T>& p, const Vec3<T>& h) {
  return p.distribution == Distribution::beckmann ? beckmann_d(h, p.alpha_x, p.alpha_y)
                                                  : gaussian_d(h, p.alpha_x, p.gaussian_k);
}

/// Masking of one direction, consistent with microfacet_g (used by the white furnace).
template <class T>
inline T microfacet_g1(const MaterialParams<T>& p, const Vec3<T>& w, const Vec3<T>& h) {
  return p.masking == Masking::v_cavity ? v_cavity_g1(w, h)
                                        : smith_g1(w, h, p.alpha_x, p.alpha_y, p.smith_form);
}

/// The shadowing-masking term the material selects. Smith is the Beckmann Smith function:
/// with the Gaussian D it is an approximation (the white-furnace check measures how good).
template <class T>
inline T microfacet_g(const MaterialParams<T>& p, const Vec3<T>& wi, const Vec3<T>& wo,
                      const Vec3<T>& h) {
  switch (p.masking) {
    case Masking::v_cavity:
      return v_cavity_g(wi, wo, h);
    case Masking::smith_separable:
      return smith_g_separable(wi, wo, h, p.alpha_x, p.alpha_y, p.smith_form);
    case Masking::smith_correlated:
    default:
      return smith_g_correlated(wi, wo, h, p.alpha_x, p.alpha_y, p.smith_form);
  }
}

/// The Fresnel term of channel c (0, 1, 2). cos_d = wi.h; cos_o = n.wo (only the notes' Schlick
/// uses it). The fitter, whose channels share the Fresnel parameters, evaluates channel 0 only.
template <class T>
inline T fresnel_channel(const MaterialParams<T>& p, int c, T cos_d, T cos_o) {
  switch (p.fresnel) {
    case FresnelType::dielectric:
      return fresnel_dielectric(cos_d, p.eta[c]);
    case FresnelType::conductor:
      return fresnel_conductor(cos_d, p.eta[c], p.k[c]);
    case FresnelType::schlick:
      return fresnel_schlick(p.schlick_cosine == SchlickCosine::h_dot_wi ? cos_d : cos_o, p.f0[c]);
    case FresnelType::none:
    default:
      return T(1);
  }
}

/// The Fresnel term, all channels: fresnel_channel() for c = 0, 1, 2, written with the Rgb
/// overloads so that Schlick's (1 - c)^5 is computed once (three fresnel_channel calls cost the
/// scalar path 10%).
template <class T>
inline Rgb<T> fresnel_term(const MaterialParams<T>& p, T cos_d, T cos_o) {
  switch (p.fresnel) {
    case FresnelType::dielectric:
      return fresnel_dielectric(cos_d, p.eta);
    case FresnelType::conductor:
      return fresnel_conductor(cos_d, p.eta, p.k);
    case FresnelType::schlick:
      return fresnel_schlick(p.schlick_cosine == SchlickCosine::h_dot_wi ? cos_d : cos_o, p.f0);
    case FresnelType::none:
    default:
      return Rgb<T>(T(1));
  }
}

/// Every term of one evaluation, for inspection (`brdfkit eval`) and tests.
template <class T>
struct Terms {
  T d = T(0);
  T g = T(0);
  Rgb<T> fresnel = Rgb<T>(T(0));
  Rgb<T> diffuse = Rgb<T>(T(0));   ///< kd / pi
  Rgb<T> specular = Rgb<T>(T(0));  ///< ks D G F / (denominator cos_i cos_o)
  Rgb<T> f = Rgb<T>(T(0));         ///< diffuse + specular
};

/// Beckmann D with the V-cavity G for a reflection pair, from s = wi + wo (h = s / |s|,
/// |s|^2 = len2) without normalising h:
///   tan^2(theta_h) / alpha^2 = ((sx/ax)^2 + (sy/ay)^2) / sz^2     (from components, as beckmann_d)
///   1 / hz^4 = (len2 / sz^2)^2,   G = min(1, 2 hz cmin / (h.wo)) = min(1, 4 sz cmin / len2)
/// (h.wo = |s| / 2 for unit vectors). Two divisions that depend only on the inputs,
/// 1 / (sz^2 len2) and 1 / (cos_i cos_o), instead of four in a chain (1/|s|, 1/hz^2, 1/(h.wo),
/// then the denominator), and the square root only for cos_d: the scalar path is latency-bound
/// and the batch kernel divider-bound. Same cut-off as beckmann_d (exponent >= 80: D = 0).
/// cos_i cos_o is floored at the smallest normal number of T (a denormal product would make
/// 1/(cos_i cos_o) infinite). Where sz^2 len2 underflows (both cosines below ~2e-10 in float,
/// ~1e-77 in double) D is 0, where beckmann_d may still give a finite value.
template <class T>
struct BeckmannVCavity {
  T d, g;      ///< D (0 when cut off or invalid) and G (0 when invalid)
  T inv_cos;   ///< 1 / (cos_i cos_o), 1 when invalid
  T cos_d;     ///< wi.h, 0 when invalid
  bool valid;  ///< both directions strictly above the horizon
};
template <class T>
inline BeckmannVCavity<T> beckmann_v_cavity(const Vec3<T>& wi, const Vec3<T>& wo, T inv_alpha_x,
                                            T inv_alpha_y) {
  using core::select;
  BeckmannVCavity<T> r;
  const T iz = wi.z, oz = wo.z;
  r.valid = core::both_positive(iz, oz);
  const T sx = wi.x + wo.x, sy = wi.y + wo.y, sz = iz + oz;
  const T sz2 = sz * sz, len2 = sx * sx + sy * sy + sz2;
  const T u = T(1) / select(r.valid, sz2 * len2, T(1));
  r.inv_cos = T(1) / select(r.valid, core::max(iz * oz, std::numeric_limits<T>::min()), T(1));
  r.cos_d = select(r.valid, T(0.5) * core::sqrt(select(r.valid, len2, T(1))), T(0));
  const T inv_sz2 = u * len2;
  const T t2 = core::sqr(sx * inv_alpha_x) + core::sqr(sy * inv_alpha_y);
  const T cut = T(kBeckmannMaxExponent);
  const T e = select(r.valid, t2 * inv_sz2, T(2) * cut);
  const bool keep = e < cut;   // false for NaN (underflowed u)
  const T q = len2 * inv_sz2;  // 1 / hz^2
  const T d = core::exp_nonpositive(-select(keep, e, T(0))) *
              (T(core::kInvPi) * inv_alpha_x * inv_alpha_y) * q * q;
  r.d = select(keep, d, T(0));
  r.g = select(r.valid, core::min(T(1), T(4) * sz * core::min(iz, oz) * (u * sz2)), T(0));
  return r;
}

template <class T>
inline Terms<T> material_terms(const MaterialParams<T>& p, const Vec3<T>& wi, const Vec3<T>& wo) {
  using core::select;
  Terms<T> t;
  t.diffuse = lambert(p.kd, wi, wo);
  if (p.model == Model::lambert) {
    t.f = t.diffuse;
    return t;
  }
  if constexpr (std::is_floating_point_v<T>) {  // ceres::Jet keeps the general path
    if (p.distribution == Distribution::beckmann && p.masking == Masking::v_cavity) {
      const T inv_denom = inverse_denominator_constant<T>(p.denominator);
      const BeckmannVCavity<T> b = beckmann_v_cavity(wi, wo, T(1) / p.alpha_x, T(1) / p.alpha_y);
      t.d = b.d;
      t.g = b.g;
      t.fresnel = fresnel_term(p, b.cos_d, wo.z);
      t.specular = p.ks * t.fresnel * (b.d * b.g * b.inv_cos * inv_denom);
      t.f = t.diffuse + t.specular;
      return t;
    }
  }
  const HalfVector<T> g = half_vector(wi, wo);
  t.d = microfacet_d(p, g.h);
  t.g = microfacet_g(p, wi, wo, g.h);
  t.fresnel = fresnel_term(p, g.cos_d, g.cos_o);
  const T denom = denominator_constant<T>(p.denominator) * select(g.valid, g.cos_i * g.cos_o, T(1));
  const T s = select(g.valid, t.d * t.g / denom, T(0));
  t.specular = p.ks * t.fresnel * s;
  t.f = t.diffuse + t.specular;
  return t;
}

/// f(wi, wo) per channel (cosine excluded).
template <class T>
inline Rgb<T> eval_material(const MaterialParams<T>& p, const Vec3<T>& wi, const Vec3<T>& wo) {
  return material_terms(p, wi, wo).f;
}

}  // namespace brdfkit
