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
#include "brdfkit/brdf/ggx.hpp"
#include "brdfkit/brdf/lambert.hpp"
#include "brdfkit/brdf/model.hpp"
#include "brdfkit/brdf/smith.hpp"
#include "brdfkit/brdf/v_cavity.hpp"

namespace brdfkit {

/// Recomputes what depends on other parameters (the distribution's update_derived_term: the
/// Gaussian's k). Call after changing alpha.
template <class T>
inline void update_derived(MaterialParams<T>& p) {
  visit(p.distribution, [&](auto d) { update_derived_term(d, p); });
}

// The C++ body of each table entry (model.hpp), as an overload on its tag: visit() picks it.
// A body receives only the parameters it reads (a Lobe for the microfacet terms; eta, k, f0 for
// Fresnel), never the whole material: in the batch evaluator's loops they stay in registers.
// The distributions' bodies (d_term, the Lambda stages, the samplers) are in their own headers
// (beckmann.hpp, gaussian.hpp, ggx.hpp), the Fresnel entries' beside them in model.hpp, and the
// maskings' (g1_term: one direction, for the white furnace and the sampling weights; g_term;
// g_of_g1_term) in theirs (v_cavity.hpp, smith.hpp), on the tags of the masking, the
// distribution and the Smith form.

/// f(tags...) with the tags of the material's masking, distribution and Smith form.
template <class T, class F>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline decltype(auto)
visit_masking(const MaterialParams<T>& p, F&& f) {
  return visit(p.masking, [&](auto m) BRDFKIT_INLINE_LAMBDA {
    // the V-cavity reads neither D nor the Smith form: one instantiation, not one per pair
    if constexpr (!term(decltype(m)::value).smith)
      return f(m, kUnreadDistribution, Tag<SmithForm::exact>{});
    else
      return visit(p.distribution, [&](auto d) BRDFKIT_INLINE_LAMBDA {
        return visit(p.smith_form, [&](auto s) BRDFKIT_INLINE_LAMBDA { return f(m, d, s); });
      });
  });
}

/// The microfacet distribution the material selects.
template <class T>
inline T microfacet_d(const MaterialParams<T>& p, const Vec3<T>& h) {
  return visit(p.distribution,
               [&](auto d) BRDFKIT_INLINE_LAMBDA { return d_term(d, lobe_of(p), h); });
}

/// Masking of one direction, consistent with microfacet_g (used by the white furnace).
template <class T>
inline T microfacet_g1(const MaterialParams<T>& p, const Vec3<T>& w, const Vec3<T>& h) {
  return visit_masking(p, [&](auto m, auto d, auto s)
                              BRDFKIT_INLINE_LAMBDA { return g1_term(m, d, s, lobe_of(p), w, h); });
}

/// The shadowing-masking term the material selects.
template <class T>
inline T microfacet_g(const MaterialParams<T>& p, const Vec3<T>& wi, const Vec3<T>& wo,
                      const Vec3<T>& h) {
  return visit_masking(p, [&](auto m, auto d, auto s) BRDFKIT_INLINE_LAMBDA {
    return g_term(m, d, s, lobe_of(p), wi, wo, h);
  });
}

/// The Fresnel term of channel c (0, 1, 2). The fitter, whose channels share the Fresnel
/// parameters, evaluates channel 0 only.
template <class T>
inline T fresnel_channel(const MaterialParams<T>& p, int c, T cos_d, T cos_o) {
  return visit(p.fresnel, [&](auto f) BRDFKIT_INLINE_LAMBDA {
    constexpr FresnelType F = decltype(f)::value;
    return f_term(f, fresnel_param<F, 0>(p)[c], fresnel_param<F, 1>(p)[c], p.schlick_cosine, cos_d,
                  cos_o);
  });
}

/// The Fresnel term, all channels.
template <class T>
inline Rgb<T> fresnel_term(const MaterialParams<T>& p, T cos_d, T cos_o) {
  return visit(p.fresnel, [&](auto f) BRDFKIT_INLINE_LAMBDA {
    constexpr FresnelType F = decltype(f)::value;
    return f_term(f, fresnel_param<F, 0>(p), fresnel_param<F, 1>(p), p.schlick_cosine, cos_d,
                  cos_o);
  });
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
  T d, g;               ///< D (0 when cut off or invalid) and G (0 when invalid)
  T inv_cos;            ///< 1 / (cos_i cos_o), 1 when invalid
  T cos_d;              ///< wi.h, 0 when invalid
  core::Mask<T> valid;  ///< both directions strictly above the horizon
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
  r.inv_cos = T(1) / select(r.valid, core::max(iz * oz, core::smallest_normal<T>()), T(1));
  r.cos_d = select(r.valid, T(0.5) * core::sqrt(select(r.valid, len2, T(1))), T(0));
  const T inv_sz2 = u * len2;
  const T t2 = core::sqr(sx * inv_alpha_x) + core::sqr(sy * inv_alpha_y);
  const T cut = T(kBeckmannMaxExponent);
  const T e = select(r.valid, t2 * inv_sz2, T(2) * cut);
  const auto keep = e < cut;   // false for NaN (underflowed u)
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
