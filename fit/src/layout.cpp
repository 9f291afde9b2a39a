#include "brdfkit/fit/layout.hpp"

#include <algorithm>

namespace brdfkit::fit {

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> n{"kd_r",      "kd_g",     "kd_b",        "ks_r",
                                          "ks_g",      "ks_b",     "log_alpha_x", "log_alpha_y",
                                          "fresnel_0", "fresnel_1"};
  return n;
}

std::string slot_label(const MaterialParams<double>& s, int slot) {
  if (slot == kLogAlphaX) return "alpha_x";
  if (slot == kLogAlphaY) return "alpha_y";
  if (slot == kFresnel0 || slot == kFresnel1) {
    const ParamSpec* spec = fresnel_slot_param(s.fresnel, slot - kFresnel0);
    return spec ? std::string(spec->json) : parameter_names()[static_cast<std::size_t>(slot)];
  }
  return parameter_names()[static_cast<std::size_t>(slot)];
}

std::vector<bool> free_parameters(const MaterialParams<double>& s) {
  std::vector<bool> f(kParams, false);
  for (int c = 0; c < 3; ++c) f[kKd + c] = true;
  if (s.model == Model::lambert) return f;
  for (int c = 0; c < 3; ++c) f[kKs + c] = true;
  f[kLogAlphaX] = true;
  f[kLogAlphaY] = s.alpha_x != s.alpha_y;
  for (int i = 0; i < 2; ++i) f[kFresnel0 + i] = fresnel_slot_param(s.fresnel, i) != nullptr;
  return f;
}

void parameter_bounds(const MaterialParams<double>& s, double lo[kParams], double hi[kParams]) {
  for (int c = 0; c < 3; ++c) {
    lo[kKd + c] = kKdParam.search.lo, hi[kKd + c] = kKdParam.search.hi;
    lo[kKs + c] = kKsParam.search.lo, hi[kKs + c] = kKsParam.search.hi;
  }
  lo[kLogAlphaX] = lo[kLogAlphaY] = std::log(kAlphaParam.search.lo);
  hi[kLogAlphaX] = hi[kLogAlphaY] = std::log(kAlphaParam.search.hi);
  for (int i = 0; i < 2; ++i) {
    const ParamSpec* spec = fresnel_slot_param(s.fresnel, i);
    lo[kFresnel0 + i] = spec ? spec->search.lo : 0;
    hi[kFresnel0 + i] = spec ? spec->search.hi : 0;
  }
}

std::vector<double> pack(const MaterialParams<double>& p) {
  std::vector<double> x(kParams, 0);
  for (int c = 0; c < 3; ++c) x[kKd + c] = p.kd[c], x[kKs + c] = p.ks[c];
  const Range& a = kAlphaParam.search;
  x[kLogAlphaX] = std::log(std::clamp(p.alpha_x, a.lo, a.hi));
  x[kLogAlphaY] = std::log(std::clamp(p.alpha_y, a.lo, a.hi));
  for (int i = 0; i < 2; ++i)
    if (const ParamSpec* spec = fresnel_slot_param(p.fresnel, i))
      x[kFresnel0 + i] = p.colour(spec->json)->x;
  return x;
}

}  // namespace brdfkit::fit
