// The fit's parameter vector: the one owner of its layout. Every slot has a name; the Fresnel
// slots say which of the template's Fresnel parameters they hold, and every bound is the
// ParamSpec search range of the table of terms (brdf/model.hpp).
//
//   slot  0-2   kd_r, kd_g, kd_b        (kKdParam)
//   slot  3-5   ks_r, ks_g, ks_b        (kKsParam)
//   slot  6, 7  log_alpha_x, log_alpha_y (kAlphaParam, through its log; y is free only when the
//               template is anisotropic)
//   slot  8, 9  fresnel_0, fresnel_1     (the Fresnel entry's parameters, shared by the channels:
//               dielectric eta; conductor eta, k; Schlick f0)
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit::fit {

inline constexpr int kParams = 10;
enum Slot : int { kKd = 0, kKs = 3, kLogAlphaX = 6, kLogAlphaY = 7, kFresnel0 = 8, kFresnel1 = 9 };

/// Slot names, as the fit block's "sigma" and "at_bound" name them.
const std::vector<std::string>& parameter_names();

/// The table's parameter held by Fresnel slot i (0 or 1) for a template's Fresnel type;
/// nullptr when that slot is unused.
inline const ParamSpec* fresnel_slot_param(FresnelType f, int i) {
  return term(f).params[static_cast<std::size_t>(i)];
}

/// What a slot holds, for people: "kd_r", ..., "alpha_x", "eta", "k", "f0".
std::string slot_label(const MaterialParams<double>& structure, int slot);

/// Which slots are free for a template's structure.
std::vector<bool> free_parameters(const MaterialParams<double>& structure);

/// Bounds of every slot (fixed slots get [0, 0]): the search ranges of brdf/model.hpp.
void parameter_bounds(const MaterialParams<double>& structure, double lo[kParams],
                      double hi[kParams]);

/// The vector of a material's parameters (the Fresnel slots from channel 0).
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
    if (const ParamSpec* spec = fresnel_slot_param(s.fresnel, i))
      *p.colour(spec->json) = Rgb<T>(x[kFresnel0 + i]);
  update_derived(p);
  return p;
}

inline MaterialParams<double> unpack(const MaterialParams<double>& s,
                                     const std::vector<double>& x) {
  return unpack<double>(s, x.data());
}

}  // namespace brdfkit::fit
