#include "brdfkit/fit/layout.hpp"

#include <algorithm>

namespace brdfkit::fit {

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> n{
      "kd_r",        "kd_g",        "kd_b",        "ks_r",       "ks_g",
      "ks_b",        "log_alpha_x", "log_alpha_y", "fresnel_0",  "fresnel_0_g",
      "fresnel_0_b", "fresnel_1",   "fresnel_1_g", "fresnel_1_b"};
  return n;
}

std::string parameter_name(int slot) {
  const std::string& base = parameter_names()[static_cast<std::size_t>(slot % kParams)];
  return slot < kParams ? base : "lobe" + std::to_string(slot / kParams + 1) + "." + base;
}

std::vector<bool> free_parameters(const Structure& s) {
  std::vector<bool> f;
  for (std::size_t l = 0; l < s.size(); ++l) {
    std::vector<bool> one = free_parameters(s[l]);
    if (l > 0)
      for (int c = 0; c < 3; ++c) one[kKd + c] = false;  // the diffuse term is lobe 1's
    f.insert(f.end(), one.begin(), one.end());
  }
  return f;
}

void parameter_bounds(const Structure& s, double* lo, double* hi) {
  for (std::size_t l = 0; l < s.size(); ++l)
    parameter_bounds(s[l], lo + kParams * l, hi + kParams * l);
}

std::vector<double> pack(const Structure& lobes) {
  std::vector<double> x;
  for (std::size_t l = 0; l < lobes.size(); ++l) {
    std::vector<double> one = pack(lobes[l]);
    if (l > 0)
      for (int c = 0; c < 3; ++c) one[kKd + c] = 0;
    x.insert(x.end(), one.begin(), one.end());
  }
  return x;
}

std::string slot_label(const Structure& s, int slot) {
  const std::string base = slot_label(s[static_cast<std::size_t>(slot / kParams)], slot % kParams);
  return slot < kParams ? base : "lobe" + std::to_string(slot / kParams + 1) + "." + base;
}

std::string slot_label(const MaterialParams<double>& s, int slot) {
  if (slot == kLogAlphaX) return "alpha_x";
  if (slot == kLogAlphaY) return "alpha_y";
  if (slot >= kFresnel0 && slot < kFresnel0 + 6) {
    const int i = (slot - kFresnel0) / 3, c = (slot - kFresnel0) % 3;
    const ParamSpec* spec = fresnel_slot_param(s.fresnel, i);
    if (!spec) return parameter_names()[static_cast<std::size_t>(slot)];
    if (!fresnel_per_channel(s, i)) return std::string(spec->json);
    return std::string(spec->json) + "_" + "rgb"[c];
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
  for (int i = 0; i < 2; ++i)
    if (fresnel_slot_param(s.fresnel, i))
      for (int c = 0; c < (fresnel_per_channel(s, i) ? 3 : 1); ++c)
        f[static_cast<std::size_t>(fresnel_slot(i, c))] = true;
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
    for (int c = 0; c < 3; ++c) {
      lo[fresnel_slot(i, c)] = spec ? spec->search.lo : 0;
      hi[fresnel_slot(i, c)] = spec ? spec->search.hi : 0;
    }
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
      for (int c = 0; c < 3; ++c)
        x[static_cast<std::size_t>(fresnel_slot(i, c))] = (*p.colour(spec->json))[c];
  return x;
}

}  // namespace brdfkit::fit
