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
    if constexpr (!term(std::remove_cvref_t<decltype(m)>::value).smith)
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

/// Whether the pair (D, G) has sum forms (d_of_sum_term and g_of_sum_term on HalfSum,
/// conventions.hpp), so that its D G / (cos_i cos_o) comes from s = wi + wo with two divisions
/// and no normalised h (the Beckmann D and the V-cavity G have them). The scalar path and the
/// batch evaluator take it where a pair has it, the general path where not.
template <class T, Distribution D, Masking M>
inline constexpr bool kSumForm = requires(const HalfSum<T>& s, T a) {
  d_of_sum_term(Tag<D>{}, a, a, s);
  g_of_sum_term(Tag<M>{}, s);
};
/// kSumForm of a material's pair, chosen at run time.
inline bool sum_form_pair(Distribution distribution, Masking masking) {
  return visit(distribution, [&](auto d) {
    return visit(masking, [&](auto m) {
      return kSumForm<double, std::remove_cvref_t<decltype(d)>::value,
                      std::remove_cvref_t<decltype(m)>::value>;
    });
  });
}
/// D, G, 1 / (cos_i cos_o) (1 when invalid) and wi.h (0 when invalid) of a reflection pair,
/// through the sum forms; D and G are 0 where the pair is not valid.
template <class T>
struct SumSpecular {
  T d, g, inv_cos, cos_d;
};
template <class T, Distribution D, Masking M>
inline SumSpecular<T> sum_specular(Tag<D> d, Tag<M> m, const Vec3<T>& wi, const Vec3<T>& wo,
                                   T inv_alpha_x, T inv_alpha_y) {
  const HalfSum<T> s = half_sum(wi, wo);
  return {d_of_sum_term(d, inv_alpha_x, inv_alpha_y, s), g_of_sum_term(m, s), s.inv_cos, s.cos_d};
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
    if (sum_form_pair(p.distribution, p.masking)) {
      const T inv_denom = inverse_denominator_constant<T>(p.denominator);
      visit(p.distribution, [&](auto d) {
        visit(p.masking, [&](auto m) {
          constexpr Distribution D = std::remove_cvref_t<decltype(d)>::value;
          constexpr Masking M = std::remove_cvref_t<decltype(m)>::value;
          if constexpr (kSumForm<double, D, M>) {  // sum_form_pair's choice
            static_assert(kSumForm<T, D, M>, "a pair's sum forms must take every floating type");
            const SumSpecular<T> b = sum_specular(d, m, wi, wo, T(1) / p.alpha_x, T(1) / p.alpha_y);
            t.d = b.d;
            t.g = b.g;
            t.fresnel = fresnel_term(p, b.cos_d, wo.z);
            t.specular = p.ks * t.fresnel * (b.d * b.g * b.inv_cos * inv_denom);
          }
        });
      });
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
