// The Cook-Torrance V-cavity shadowing-masking term, as in the course notes:
// G = min(1, Gs, Gm), Gm = 2 (N.H)(N.V) / (V.H), Gs = 2 (N.H)(N.L) / (V.H).
#pragma once

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/model.hpp"

namespace brdfkit {

/// V-cavity masking of one direction w by facet h: min(1, 2 (n.h)(n.w) / (w.h)), 0 when w sees
/// the back of the facet. Blinn 1977 from Torrance & Sparrow 1967; in Heitz 2014 (§4) it is a
/// valid, normalised masking function for any D, of a different microsurface than Smith's.
template <class T>
inline T v_cavity_g1(const Vec3<T>& w, const Vec3<T>& h) {
  using core::select;
  const T wh = w.x * h.x + w.y * h.y + w.z * h.z;
  const auto front = core::all_positive(wh, w.z, h.z);
  const T g = T(2) * h.z * w.z / select(front, wh, T(1));
  return select(front, core::min(T(1), g), T(0));
}

/// Cook & Torrance 1982, "A Reflectance Model for Computer Graphics", the G term:
/// min(1, Gs, Gm) = min(1, 2 (n.h) min(n.wi, n.wo) / (v.h)): for a reflection pair
/// wi.h = wo.h, so the two ratios share their denominator (one division, as in the notes). The
/// mean of the two dot products is used so that G(wi, wo) = G(wo, wi) bit for bit.
template <class T>
inline T v_cavity_g(const Vec3<T>& wi, const Vec3<T>& wo, const Vec3<T>& h) {
  using core::select;
  const T vh =
      T(0.5) * ((wo.x * h.x + wo.y * h.y + wo.z * h.z) + (wi.x * h.x + wi.y * h.y + wi.z * h.z));
  const T cmin = core::min(wi.z, wo.z);
  const auto front = core::all_positive(vh, cmin, h.z);
  const T g = T(2) * h.z * cmin / select(front, vh, T(1));
  return select(front, core::min(T(1), g), T(0));
}

// The table entry's bodies (model.hpp, Masking::v_cavity), as overloads on its tag: it reads
// neither the distribution nor the Smith form (its entry's smith is false).
template <class T, Distribution D, SmithForm S>
inline T g1_term(Tag<Masking::v_cavity>, Tag<D>, Tag<S>, const Lobe<T>&, const Vec3<T>& w,
                 const Vec3<T>& h) {
  return v_cavity_g1(w, h);
}
template <class T, Distribution D, SmithForm S>
inline T g_term(Tag<Masking::v_cavity>, Tag<D>, Tag<S>, const Lobe<T>&, const Vec3<T>& wi,
                const Vec3<T>& wo, const Vec3<T>& h) {
  return v_cavity_g(wi, wo, h);
}
/// G of a reflection pair from its sum form (HalfSum, conventions.hpp): h.wo = |s| / 2 and
/// hz = sz / |s|, so 2 hz cmin / (h.wo) = 4 sz cmin / |s|^2 = 4 sz cmin sz^2 u.
template <class T>
inline T g_of_sum_term(Tag<Masking::v_cavity>, const HalfSum<T>& s) {
  return core::select(s.valid, core::min(T(1), T(4) * s.sz * s.cos_min * (s.u * s.sz2)), T(0));
}
/// G from the two directions' G1 (the reference evaluation, AnalyticBrdf): min(G1(wi), G1(wo)),
/// which v_cavity_g is for a reflection pair.
inline double g_of_g1_term(Tag<Masking::v_cavity>, double gi, double go) {
  return go < gi ? go : gi;  // std::min(gi, go)
}

}  // namespace brdfkit
