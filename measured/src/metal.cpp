#include "brdfkit/measured/metal.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "brdfkit/core/error.hpp"
#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/f82_tint.hpp"
#include "brdfkit/fresnel/schlick.hpp"

namespace brdfkit::measured {

Rgb<double> metal_reflectance_rgb(const std::vector<NkSample>& nk, const Colorimetry& c, double mu,
                                  const std::string& source) {
  if (nk.empty() || nk.front().wavelength_nm > kMetalFirstNm ||
      nk.back().wavelength_nm < kMetalLastNm)
    throw core::InputError(source, "",
                           "the n, k table does not cover " + std::to_string(kMetalFirstNm) + "-" +
                               std::to_string(kMetalLastNm) + " nm");
  std::vector<double> nm, r, one;
  for (int w = kMetalFirstNm; w <= kMetalLastNm; ++w) {
    const NkSample s = nk_at(nk, w);
    nm.push_back(w);
    r.push_back(fresnel_conductor(mu, s.n, s.k));
    one.push_back(1);
  }
  const Rgb<double> white = xyz_to_linear_srgb(c.xyz(nm, one));
  return xyz_to_linear_srgb(c.xyz(nm, r)) / white;
}

MetalF82 metal_f82(const std::string& file, const Colorimetry& c) {
  const std::vector<NkSample> nk = read_nk_table(file);
  MetalF82 m;
  m.name = std::filesystem::path(file).stem().string();
  m.f0 = metal_reflectance_rgb(nk, c, 1.0, file);
  const Rgb<double> at_mu_bar = metal_reflectance_rgb(nk, c, kF82Cosine, file);
  for (int ch = 0; ch < 3; ++ch) m.tint[ch] = at_mu_bar[ch] / fresnel_schlick(kF82Cosine, m.f0[ch]);
  for (int j = 0; j <= 1024; ++j) {
    const double mu = j / 1024.0;
    const Rgb<double> exact = metal_reflectance_rgb(nk, c, mu, file);
    const Rgb<double> f82 = fresnel_f82_tint(mu, m.f0, m.tint);
    for (int ch = 0; ch < 3; ++ch)
      if (const double e = std::abs(f82[ch] - exact[ch]); e > m.max_error)
        m.max_error = e, m.max_error_cos = mu, m.max_error_channel = ch;
  }
  return m;
}

std::vector<std::string> metal_tables() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(data_dir() / "nk", ec))
    if (e.path().extension() == ".yml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace brdfkit::measured
