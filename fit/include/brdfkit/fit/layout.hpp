// The fit's parameter vector: the one owner of its layout. Every slot has a name; the Fresnel
// slots say which of the template's Fresnel parameters they hold, and every bound is the
// ParamSpec search range of the table of terms (brdf/model.hpp).
//
//   slot  0-2    kd_r, kd_g, kd_b         (kKdParam)
//   slot  3-5    ks_r, ks_g, ks_b         (kKsParam)
//   slot  6, 7   log_alpha_x, log_alpha_y (kAlphaParam, through its log; y is free only when
//                the template is anisotropic)
//   slot  8-10   fresnel_0 (r, g, b)      the Fresnel entry's parameters: dielectric eta;
//   slot 11-13   fresnel_1 (r, g, b)      conductor eta, k; Schlick f0; F82-tint f0, tint
// A Fresnel parameter the template gives per channel ([r, g, b] in its JSON:
// MaterialParams::fresnel_rgb) is fitted per channel, in its three slots; one given as a single
// number is fitted as one value shared by the channels, in its first slot (the other two are
// fixed and unused).
// Several specular lobes (Material::lobes): lobe l's slots are l * kParams + the slot above,
// named "lobe<l+1>." + its name for l >= 1 ("lobe2.ks_r", "lobe2.log_alpha_x"); a further
// lobe's kd slots are fixed at 0 (a material has one diffuse term, lobe 1's). A Structure lists
// the lobes' templates, the first with the diffuse term (lobes_of(Material)).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "brdfkit/brdf/cook_torrance.hpp"
#include "brdfkit/brdf/material.hpp"

namespace brdfkit::fit {

inline constexpr int kParams = 14;  ///< the slots of one lobe
/// The most specular lobes the fitter takes, and so the most slots of a parameter vector.
inline constexpr int kMaxFitLobes = 2;
inline constexpr int kMaxSlots = kParams * kMaxFitLobes;
enum Slot : int { kKd = 0, kKs = 3, kLogAlphaX = 6, kLogAlphaY = 7, kFresnel0 = 8, kFresnel1 = 11 };

/// The slot of Fresnel parameter i (0 or 1), channel c.
inline constexpr int fresnel_slot(int i, int c) {
  return kFresnel0 + 3 * i + c;
}
/// The most nonlinear slots a lobe frees: log alpha_x, log alpha_y, 2 Fresnel x 3 channels.
inline constexpr int kMaxNonlinear = 8;

/// A fit's lobes: the templates of its specular lobes, the first with the diffuse term.
using Structure = std::vector<MaterialParams<double>>;
inline int slot_count(const Structure& s) {
  return kParams * static_cast<int>(s.size());
}

/// Whether the template fits Fresnel parameter i per channel (given as [r, g, b]).
inline bool fresnel_per_channel(const MaterialParams<double>& s, int i) {
  return (s.fresnel_rgb >> i & 1u) != 0;
}

/// Slot names, as the fit block's "sigma" and "at_bound" name them.
const std::vector<std::string>& parameter_names();
/// The name of any slot of a parameter vector (lobe prefix included).
std::string parameter_name(int slot);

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

// The same for several lobes: free_parameters, parameter_bounds (lo, hi: slot_count entries),
// pack and slot_label over every lobe's slots.
std::vector<bool> free_parameters(const Structure& s);
void parameter_bounds(const Structure& s, double* lo, double* hi);
std::vector<double> pack(const Structure& lobes);
std::string slot_label(const Structure& s, int slot);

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

/// Every lobe's material that x describes (lobe l from x + l kParams; the further lobes' kd
/// stays the template's 0).
template <class T>
std::vector<MaterialParams<T>> unpack_lobes(const Structure& s, const T* x,
                                            bool with_albedos = true) {
  std::vector<MaterialParams<T>> out;
  out.reserve(s.size());
  for (std::size_t l = 0; l < s.size(); ++l) {
    out.push_back(unpack<T>(s[l], x + kParams * static_cast<int>(l), with_albedos));
    if (l > 0) out.back().kd = Rgb<T>(T(0));
  }
  return out;
}

/// The material x describes: the template's name, description and structure, x's values.
inline Material unpack_material(const Material& templ, const std::vector<double>& x) {
  Material m = templ;
  const std::vector<MaterialParams<double>> l = unpack_lobes<double>(lobes_of(templ), x.data());
  m.params = l.front();
  m.lobes.assign(l.begin() + 1, l.end());
  return m;
}

}  // namespace brdfkit::fit
