// The fit's parameter vector: the one owner of its layout. Every slot has a name; the Fresnel
// slots say which of the template's Fresnel parameters they hold, and every bound is the
// ParamSpec search range of the table of terms (brdf/model.hpp).
//
//   slot  0-2    kd_r, kd_g, kd_b         (kKdParam)
//   slot  3-5    ks_r, ks_g, ks_b         (kKsParam)
//   slot  6, 7   log_alpha_x, log_alpha_y (kAlphaParam, through its log; y is free only when
//                the template is anisotropic)
//   slot  8-10   fresnel_0 (r, g, b)      the Fresnel entry's parameters: dielectric eta;
//   slot 11-13   fresnel_1 (r, g, b)      conductor eta, k; Schlick f0
// A Fresnel parameter the template gives per channel ([r, g, b] in its JSON:
// MaterialParams::fresnel_rgb) is fitted per channel, in its three slots; one given as a single
// number is fitted as one value shared by the channels, in its first slot (the other two are
// fixed and unused).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit::fit {

inline constexpr int kParams = 14;
enum Slot : int { kKd = 0, kKs = 3, kLogAlphaX = 6, kLogAlphaY = 7, kFresnel0 = 8, kFresnel1 = 11 };

/// The slot of Fresnel parameter i (0 or 1), channel c.
inline constexpr int fresnel_slot(int i, int c) {
  return kFresnel0 + 3 * i + c;
}
/// The most nonlinear slots a template frees: log alpha_x, log alpha_y, 2 Fresnel x 3 channels.
inline constexpr int kMaxNonlinear = 8;

/// Whether the template fits Fresnel parameter i per channel (given as [r, g, b]).
inline bool fresnel_per_channel(const MaterialParams<double>& s, int i) {
  return (s.fresnel_rgb >> i & 1u) != 0;
}
/// Whether any Fresnel parameter is fitted per channel (then F, and the specular shape, differ
/// between the channels).
inline bool any_fresnel_per_channel(const MaterialParams<double>& s) {
  return s.model != Model::lambert && s.fresnel_rgb != 0;
}

/// Slot names, as the fit block's "sigma" and "at_bound" name them.
const std::vector<std::string>& parameter_names();

/// The table's parameter held by Fresnel slot i (0 or 1) for a template's Fresnel type;
/// nullptr when that slot is unused.
inline const ParamSpec* fresnel_slot_param(FresnelType f, int i) {
  return term(f).params[static_cast<std::size_t>(i)];
}

/// What a slot holds, for people: "kd_r", ..., "alpha_x", "eta", "k", "f0" (shared) or
/// "eta_r", "eta_g", ... (per channel).
std::string slot_label(const MaterialParams<double>& structure, int slot);

/// Which slots are free for a template's structure.
std::vector<bool> free_parameters(const MaterialParams<double>& structure);

/// Bounds of every slot (fixed slots get [0, 0]): the search ranges of brdf/model.hpp.
void parameter_bounds(const MaterialParams<double>& structure, double lo[kParams],
                      double hi[kParams]);

/// The vector of a material's parameters (every Fresnel slot filled from its channel).
std::vector<double> pack(const MaterialParams<double>& p);

/// The material that x describes, with the template's structure, for any scalar (double or
/// ceres::Jet). with_albedos = false keeps the template's kd and ks (the residual blocks
/// handle them analytically).
template <class T>
MaterialParams<T> unpack(const MaterialParams<double>& s, const T* x, bool with_albedos = true) {
  MaterialParams<T> p = cast_params<T>(s);
  if (with_albedos) {
    p.kd = Rgb<T>(x[kKd], x[kKd + 1], x[kKd + 2]);
    if (s.model == Model::lambert) return p;
    p.ks = Rgb<T>(x[kKs], x[kKs + 1], x[kKs + 2]);
  }
  if (s.model == Model::lambert) return p;
  using std::exp;
  p.alpha_x = exp(x[kLogAlphaX]);
  p.alpha_y = s.alpha_x == s.alpha_y ? p.alpha_x : exp(x[kLogAlphaY]);
  for (int i = 0; i < 2; ++i)
    if (const ParamSpec* spec = fresnel_slot_param(s.fresnel, i)) {
      const T* v = x + fresnel_slot(i, 0);
      *p.colour(spec->json) = fresnel_per_channel(s, i) ? Rgb<T>(v[0], v[1], v[2]) : Rgb<T>(v[0]);
    }
  update_derived(p);
  return p;
}

inline MaterialParams<double> unpack(const MaterialParams<double>& s,
                                     const std::vector<double>& x) {
  return unpack<double>(s, x.data());
}

}  // namespace brdfkit::fit
