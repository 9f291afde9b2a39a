// Smith shadowing-masking for the Beckmann distribution, exact (erfc) and rational forms,
// separable and height-correlated.
#pragma once

#include "brdfkit/brdf/beckmann.hpp"

namespace brdfkit {

enum class SmithForm { exact, rational };

template <class T>
inline T smith_lambda(const Vec3<T>& w, T alpha_x, T alpha_y, SmithForm form) {
  const T a = beckmann_smith_a(w, alpha_x, alpha_y);
  return form == SmithForm::exact ? beckmann_lambda_exact_a(a) : beckmann_lambda_rational_a(a);
}

/// Smith masking of one direction: G1 = chi+(w.h) / (1 + Lambda(w)). Heitz 2014, eq. 43.
/// G1 is 0 on the horizon (w.z = 0), not 1: Lambda -> inf there.
template <class T>
inline T smith_g1(const Vec3<T>& w, const Vec3<T>& h, T alpha_x, T alpha_y, SmithForm form) {
  const T wh = w.x * h.x + w.y * h.y + w.z * h.z;
  const bool front = core::both_positive(wh, w.z);
  const T g = T(1) / (T(1) + smith_lambda(w, alpha_x, alpha_y, form));
  return core::select(front, g, T(0));
}

/// Separable form G1(wi) G1(wo): Walter et al. 2007, eq. 23; Heitz 2014, eq. 98.
template <class T>
inline T smith_g_separable(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h, T alpha_x,
                           T alpha_y, SmithForm form) {
  return smith_g1(wi, h, alpha_x, alpha_y, form) * smith_g1(wo, h, alpha_x, alpha_y, form);
}

/// Height-correlated form 1 / (1 + Lambda(wi) + Lambda(wo)): Heitz 2014, eq. 99.
template <class T>
inline T smith_g_correlated(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h, T alpha_x,
                            T alpha_y, SmithForm form) {
  const T hi = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  const T ho = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  const bool front = core::both_positive(core::min(hi, ho), core::min(wi.z, wo.z));
  // (Lambda_i + Lambda_o) first: addition is commutative, so G(wi, wo) = G(wo, wi) bit for bit
  const T g = T(1) / (T(1) + (smith_lambda(wi, alpha_x, alpha_y, form) +
                              smith_lambda(wo, alpha_x, alpha_y, form)));
  return core::select(front, g, T(0));
}

}  // namespace brdfkit
