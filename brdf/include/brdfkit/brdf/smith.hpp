// Smith shadowing-masking, separable and height-correlated, from the Lambda of any distribution;
// and its Beckmann forms, exact (erfc) and rational.
#pragma once

#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/model.hpp"

namespace brdfkit {

/// Smith masking of one direction from its Lambda: G1 = chi+(w.h) / (1 + Lambda(w)).
/// Heitz 2014, eq. 43. G1 is 0 on the horizon (w.z = 0), not 1: Lambda -> inf there.
template <class T>
inline T smith_g1_of(const Vec3<T>& w, const Vec3<T>& h, T lambda) {
  const T wh = w.x * h.x + w.y * h.y + w.z * h.z;
  const auto front = core::both_positive(wh, w.z);
  return core::select(front, T(1) / (T(1) + lambda), T(0));
}

/// Height-correlated form 1 / (1 + Lambda(wi) + Lambda(wo)): Heitz 2014, eq. 99.
/// lambda_sum = Lambda(wi) + Lambda(wo), added in that order by every caller so that
/// G(wi, wo) = G(wo, wi) bit for bit (addition is commutative).
template <class T>
inline T smith_g_correlated_of(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h,
                               T lambda_sum) {
  const T hi = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  const T ho = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  const auto front = core::both_positive(core::min(hi, ho), core::min(wi.z, wo.z));
  return core::select(front, T(1) / (T(1) + lambda_sum), T(0));
}

/// G1(wi) G1(wo) from Lambda ratios: den_i den_o / ((den_i + num_i) (den_o + num_o)), one
/// division; 0 where smith_g1_of gives 0 for either direction.
template <class T>
inline T smith_g_separable_of(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h,
                              const LambdaRatio<T>& li, const LambdaRatio<T>& lo) {
  const T hi = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  const T ho = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  const T den = (li.den + li.num) * (lo.den + lo.num);
  const auto front = core::both_positive(core::min(hi, ho), core::min(core::min(wi.z, wo.z), den));
  return core::select(front, li.den * lo.den / core::select(front, den, T(1)), T(0));
}
/// 1 / (1 + Lambda(wi) + Lambda(wo)) from Lambda ratios: den_i den_o / (den_i den_o +
/// num_i den_o + num_o den_i), one division, symmetric in wi and wo bit for bit.
template <class T>
inline T smith_g_correlated_of(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h,
                               const LambdaRatio<T>& li, const LambdaRatio<T>& lo) {
  const T hi = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  const T ho = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  const T dd = li.den * lo.den;
  const T den = dd + (li.num * lo.den + lo.num * li.den);
  const auto front = core::both_positive(core::min(hi, ho), core::min(core::min(wi.z, wo.z), den));
  return core::select(front, dd / core::select(front, den, T(1)), T(0));
}

// The table entries' bodies (model.hpp, Masking::smith_separable and smith_correlated), as
// overloads on their tags, from the distribution's Lambda (its header's lambda_term and
// lambda_ratio_term) in the Smith form.

/// G from the two directions' Lambdas (T) or Lambda ratios (LambdaRatio<T>, one division): the
/// one composition each form has, which g_term and the batch evaluator's loops share.
template <class T>
inline T g_of_lambdas_term(Tag<Masking::smith_separable>, const Vec3<T>& wi, const Vec3<T>& wo,
                           const Vec3<T>& h, T li, T lo) {
  return smith_g1_of(wi, h, li) * smith_g1_of(wo, h, lo);
}
template <class T>
inline T g_of_lambdas_term(Tag<Masking::smith_separable>, const Vec3<T>& wi, const Vec3<T>& wo,
                           const Vec3<T>& h, const LambdaRatio<T>& li, const LambdaRatio<T>& lo) {
  return smith_g_separable_of(wi, wo, h, li, lo);
}
template <class T>
inline T g_of_lambdas_term(Tag<Masking::smith_correlated>, const Vec3<T>& wi, const Vec3<T>& wo,
                           const Vec3<T>& h, T li, T lo) {
  return smith_g_correlated_of(wi, wo, h, li + lo);
}
template <class T>
inline T g_of_lambdas_term(Tag<Masking::smith_correlated>, const Vec3<T>& wi, const Vec3<T>& wo,
                           const Vec3<T>& h, const LambdaRatio<T>& li, const LambdaRatio<T>& lo) {
  return smith_g_correlated_of(wi, wo, h, li, lo);
}

/// Smith G1 from the distribution's Lambda, for both Smith forms of G.
template <class T, Masking M, Distribution D, SmithForm S>
requires(term(M).smith) inline T
    g1_term(Tag<M>, Tag<D> d, Tag<S> s, const Lobe<T>& l, const Vec3<T>& w, const Vec3<T>& h) {
  return smith_g1_of(w, h, lambda_term(d, s, l, w));
}
/// G: where Lambda is a ratio, from the two ratios over one division.
template <class T, Masking M, Distribution D, SmithForm S>
requires(term(M).smith) inline T g_term(Tag<M> m, Tag<D> d, Tag<S> s, const Lobe<T>& l,
                                        const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h) {
  if constexpr (kLambdaIsRatio<T, D, S>)
    return g_of_lambdas_term(m, wi, wo, h, lambda_ratio_term(d, s, l, wi),
                             lambda_ratio_term(d, s, l, wo));
  else
    return g_of_lambdas_term(m, wi, wo, h, lambda_term(d, s, l, wi), lambda_term(d, s, l, wo));
}
/// G from the two directions' G1 (the reference evaluation, AnalyticBrdf).
inline double g_of_g1_term(Tag<Masking::smith_separable>, double gi, double go) {
  return gi * go;
}
inline double g_of_g1_term(Tag<Masking::smith_correlated>, double gi, double go) {
  return gi > 0 && go > 0 ? 1 / (1 / gi + 1 / go - 1) : 0;
}

/// Beckmann's Lambda in the chosen form.
template <class T>
inline T smith_lambda(const Vec3<T>& w, T alpha_x, T alpha_y, SmithForm form) {
  return form == SmithForm::exact ? beckmann_lambda_exact_a(beckmann_smith_a(w, alpha_x, alpha_y))
                                  : beckmann_lambda_rational(w, alpha_x, alpha_y);
}

/// Beckmann Smith G1.
template <class T>
inline T smith_g1(const Vec3<T>& w, const Vec3<T>& h, T alpha_x, T alpha_y, SmithForm form) {
  return smith_g1_of(w, h, smith_lambda(w, alpha_x, alpha_y, form));
}

/// Beckmann, separable form G1(wi) G1(wo): Walter et al. 2007, eq. 23; Heitz 2014, eq. 98.
template <class T>
inline T smith_g_separable(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h, T alpha_x,
                           T alpha_y, SmithForm form) {
  return smith_g1(wi, h, alpha_x, alpha_y, form) * smith_g1(wo, h, alpha_x, alpha_y, form);
}

/// Beckmann, height-correlated form.
template <class T>
inline T smith_g_correlated(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h, T alpha_x,
                            T alpha_y, SmithForm form) {
  return smith_g_correlated_of(
      wi, wo, h,
      smith_lambda(wi, alpha_x, alpha_y, form) + smith_lambda(wo, alpha_x, alpha_y, form));
}

}  // namespace brdfkit
