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

/// Recomputes what depends on other parameters (the Gaussian's k). Call after changing alpha.
template <class T>
inline void update_derived(MaterialParams<T>& p) {
  if (p.distribution == Distribution::gaussian) p.gaussian_k = gaussian_d_norm(p.alpha_x);
}

// The C++ body of each table entry (model.hpp), as an overload on its tag: visit() picks it.
// A body receives only the parameters it reads (a Lobe for the microfacet terms; eta, k, f0 for
// Fresnel), never the whole material: in the batch evaluator's loops they stay in registers.

/// The microfacet parameters the D, Lambda and G bodies read.
template <class T>
struct Lobe {
  T alpha_x, alpha_y;
  T gaussian_k;  ///< the Gaussian D's normalisation (update_derived)
};
template <class T>
inline Lobe<T> lobe_of(const MaterialParams<T>& p) {
  return {p.alpha_x, p.alpha_y, p.gaussian_k};
}

template <class T>
inline T d_term(Tag<Distribution::beckmann>, const Lobe<T>& l, const Vec3<T>& h) {
  return beckmann_d(h, l.alpha_x, l.alpha_y);
}
/// Beckmann's D in its two stages (beckmann_d_exponent, beckmann_d_of_exponent), which the
/// batch evaluator runs in two loops (bench_eval, float, exact Smith + Schlick: 16.6 -> 15.5 us
/// per 8192 pairs). beckmann_d is the two composed.
template <class T>
inline BeckmannExponent<T> d_exponent_term(Tag<Distribution::beckmann>, const Lobe<T>& l,
                                           const Vec3<T>& h) {
  return beckmann_d_exponent(h, T(1) / l.alpha_x, T(1) / l.alpha_y);
}
template <class T>
inline T d_of_exponent_term(Tag<Distribution::beckmann>, const Lobe<T>& l,
                            const BeckmannExponent<T>& x) {
  return beckmann_d_of_exponent(x, T(1) / l.alpha_x, T(1) / l.alpha_y);
}
template <class T>
inline T d_term(Tag<Distribution::gaussian>, const Lobe<T>& l, const Vec3<T>& h) {
  return gaussian_d(h, l.alpha_x, l.gaussian_k);
}
template <class T>
inline T d_term(Tag<Distribution::ggx>, const Lobe<T>& l, const Vec3<T>& h) {
  return ggx_d(h, l.alpha_x, l.alpha_y);
}

/// Whether the entry's Lambda is a ratio in T (lambda_ratio_term): GGX's and the rational form's
/// in every type, and Beckmann's exact one in float (double and Jets keep its erfc form, whose
/// accuracy a ratio would not improve and whose Jets would carry the ratio's extra products).
template <class T, Distribution D, SmithForm S>
inline constexpr bool kLambdaIsRatio =
    D == Distribution::ggx || S == SmithForm::rational || core::narrow_range<T>;

/// Whether the ratio is Beckmann's exact one, which splits in two stages: the argument a of the
/// direction (beckmann_smith_a: a square root and a division) and the ratio of a (an exp and two
/// polynomials). The batch evaluator runs each stage in a loop of its own, a shorter dependency
/// chain per iteration (bench_eval, float, exact Smith + Schlick: 20.1 -> 16.0 us per 8192).
// (a function body: clang-format 14 reads `>&&` in a variable template's initialiser as an
// rvalue reference and glues the operators)
template <class T, Distribution D, SmithForm S>
constexpr bool lambda_has_argument() {
  return D != Distribution::ggx && S == SmithForm::exact && kLambdaIsRatio<T, D, S>;
}
template <class T, Distribution D, SmithForm S>
inline constexpr bool kLambdaHasArgument = lambda_has_argument<T, D, S>();

/// The two stages, Beckmann's (the Gaussian takes Beckmann's Lambda, below); no overload for
/// another distribution, so one whose kLambdaHasArgument is true must bring its own.
template <class T, SmithForm S>
inline T lambda_argument_term(Tag<Distribution::beckmann>, Tag<S>, const Lobe<T>& l,
                              const Vec3<T>& w) {
  static_assert(kLambdaHasArgument<T, Distribution::beckmann, S>);
  return beckmann_smith_a(w, l.alpha_x, l.alpha_y);
}
template <class T, SmithForm S>
inline T lambda_argument_term(Tag<Distribution::gaussian>, Tag<S> s, const Lobe<T>& l,
                              const Vec3<T>& w) {
  return lambda_argument_term(Tag<Distribution::beckmann>{}, s, l, w);
}
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_of_argument_term(Tag<Distribution::beckmann>, Tag<S>, T a) {
  static_assert(kLambdaHasArgument<T, Distribution::beckmann, S>);
  return beckmann_lambda_exact_ratio_a(a);
}
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_of_argument_term(Tag<Distribution::gaussian>, Tag<S> s, T a) {
  return lambda_ratio_of_argument_term(Tag<Distribution::beckmann>{}, s, a);
}

/// Smith's Lambda as a ratio (where kLambdaIsRatio), one overload per distribution: a
/// distribution without one does not compile under a Smith masking, never falls back.
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_term(Tag<Distribution::beckmann> d, Tag<S> s, const Lobe<T>& l,
                                        const Vec3<T>& w) {
  static_assert(kLambdaIsRatio<T, Distribution::beckmann, S>);
  if constexpr (S == SmithForm::rational)
    return beckmann_lambda_rational_ratio(w, l.alpha_x, l.alpha_y);
  else
    return lambda_ratio_of_argument_term(d, s, lambda_argument_term(d, s, l, w));
}
/// The Gaussian D has no closed-form Lambda: it takes Beckmann's, an approximation (the
/// white-furnace check measures how good).
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_term(Tag<Distribution::gaussian>, Tag<S> s, const Lobe<T>& l,
                                        const Vec3<T>& w) {
  return lambda_ratio_term(Tag<Distribution::beckmann>{}, s, l, w);
}
template <class T, SmithForm S>
inline LambdaRatio<T> lambda_ratio_term(Tag<Distribution::ggx>, Tag<S>, const Lobe<T>& l,
                                        const Vec3<T>& w) {
  return ggx_lambda_ratio(w, l.alpha_x, l.alpha_y);  // exact and closed-form: no rational form
}

/// Smith's Lambda of the distribution in the Smith form, one overload per distribution (as
/// lambda_ratio_term). GGX has its own (exact; the reader refuses "rational" for it); the
/// Gaussian takes Beckmann's.
template <class T, SmithForm S>
inline T lambda_term(Tag<Distribution::beckmann>, Tag<S>, const Lobe<T>& l, const Vec3<T>& w) {
  if constexpr (S == SmithForm::exact)
    return beckmann_lambda_exact_a(beckmann_smith_a(w, l.alpha_x, l.alpha_y));
  else
    return beckmann_lambda_rational(w, l.alpha_x, l.alpha_y);
}
template <class T, SmithForm S>
inline T lambda_term(Tag<Distribution::gaussian>, Tag<S> s, const Lobe<T>& l, const Vec3<T>& w) {
  return lambda_term(Tag<Distribution::beckmann>{}, s, l, w);
}
template <class T, SmithForm S>
inline T lambda_term(Tag<Distribution::ggx>, Tag<S>, const Lobe<T>& l, const Vec3<T>& w) {
  return ggx_lambda(w, l.alpha_x, l.alpha_y);
}

// Masking bodies: g1_term (one direction; the white furnace and the sampling weights) and
// g_term, on the tags of the masking, the distribution and the Smith form (the V-cavity
// ignores the last two).
template <class T, Distribution D, SmithForm S>
inline T g1_term(Tag<Masking::v_cavity>, Tag<D>, Tag<S>, const Lobe<T>&, const Vec3<T>& w,
                 const Vec3<T>& h) {
  return v_cavity_g1(w, h);
}
/// Smith G1 from the distribution's Lambda, for both Smith forms of G.
/// (The V-cavity overload above is the more specialised one: partial ordering picks it.)
template <class T, Masking M, Distribution D, SmithForm S>
inline T g1_term(Tag<M>, Tag<D> d, Tag<S> s, const Lobe<T>& l, const Vec3<T>& w, const Vec3<T>& h) {
  static_assert(M == Masking::smith_separable || M == Masking::smith_correlated);
  return smith_g1_of(w, h, lambda_term(d, s, l, w));
}

template <class T, Distribution D, SmithForm S>
inline T g_term(Tag<Masking::v_cavity>, Tag<D>, Tag<S>, const Lobe<T>&, const Vec3<T>& wi,
                const Vec3<T>& wo, const Vec3<T>& h) {
  return v_cavity_g(wi, wo, h);
}
/// Where Lambda is a ratio, G over one division from the two ratios (smith.hpp).
template <class T, Distribution D, SmithForm S>
inline T g_term(Tag<Masking::smith_separable> m, Tag<D> d, Tag<S> s, const Lobe<T>& l,
                const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h) {
  if constexpr (kLambdaIsRatio<T, D, S>)
    return smith_g_separable_of(wi, wo, h, lambda_ratio_term(d, s, l, wi),
                                lambda_ratio_term(d, s, l, wo));
  else
    return g1_term(m, d, s, l, wi, h) * g1_term(m, d, s, l, wo, h);
}
template <class T, Distribution D, SmithForm S>
inline T g_term(Tag<Masking::smith_correlated>, Tag<D> d, Tag<S> s, const Lobe<T>& l,
                const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h) {
  if constexpr (kLambdaIsRatio<T, D, S>)
    return smith_g_correlated_of(wi, wo, h, lambda_ratio_term(d, s, l, wi),
                                 lambda_ratio_term(d, s, l, wo));
  else
    return smith_g_correlated_of(wi, wo, h, lambda_term(d, s, l, wi) + lambda_term(d, s, l, wo));
}

/// f(tags...) with the tags of the material's masking, distribution and Smith form.
template <class T, class F>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline decltype(auto)
visit_masking(const MaterialParams<T>& p, F&& f) {
  return visit(p.masking, [&](auto m) BRDFKIT_INLINE_LAMBDA {
    // the V-cavity reads neither D nor the Smith form: one instantiation, not one per pair
    if constexpr (decltype(m)::value == Masking::v_cavity)
      return f(m, Tag<Distribution::beckmann>{}, Tag<SmithForm::exact>{});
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
