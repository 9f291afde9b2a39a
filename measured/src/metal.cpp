#include "brdfkit/measured/metal.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <tuple>
#include <utility>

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

namespace {

// Sum of squares of fresnel_conductor(mu_j, eta, k) - r_j over the cosines mu_j = j / (n - 1).
double conductor_misfit(const std::vector<double>& r, double eta, double k) {
  double s = 0;
  const double last = static_cast<double>(r.size() - 1);
  for (std::size_t j = 0; j < r.size(); ++j)
    s += core::sqr(fresnel_conductor(static_cast<double>(j) / last, eta, k) - r[j]);
  return s;
}

// The (eta, k) of least misfit to r: a 61 x 61 grid in log eta and log k over eta in [0.01, 10]
// (kConductorEtaParam's search box) and k in [1e-3, 20] (kConductorKParam's, from 1e-3 rather
// than 0 on a log grid), then six rounds of a 9 x 9 grid around the best, each a quarter of the
// last one's span, kept in the box. Final steps: 5.6e-5 in log eta, 8.1e-5 in log k.
std::pair<double, double> fit_conductor(const std::vector<double>& r) {
  const double le0 = std::log(0.01), le1 = std::log(10.0), lk0 = std::log(1e-3),
               lk1 = std::log(20.0);
  double best = std::numeric_limits<double>::infinity(), be = 0, bk = 0;
  auto scan = [&](double ce, double ck, double se, double sk, int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double le = std::clamp(ce + se * (i / double(n - 1) - 0.5), le0, le1);
        const double lk = std::clamp(ck + sk * (j / double(n - 1) - 0.5), lk0, lk1);
        if (const double m = conductor_misfit(r, std::exp(le), std::exp(lk)); m < best)
          best = m, be = le, bk = lk;
      }
  };
  scan(0.5 * (le0 + le1), 0.5 * (lk0 + lk1), le1 - le0, lk1 - lk0, 61);
  double se = (le1 - le0) / 30, sk = (lk1 - lk0) / 30;
  for (int round = 0; round < 6; ++round, se /= 4, sk /= 4) scan(be, bk, 2 * se, 2 * sk, 9);
  return {std::exp(be), std::exp(bk)};
}

}  // namespace

MetalConductor metal_conductor(const std::string& file, const Colorimetry& c) {
  const std::vector<NkSample> nk = read_nk_table(file);
  MetalConductor m;
  m.name = std::filesystem::path(file).stem().string();
  std::vector<Rgb<double>> rgb(1025);
  for (int j = 0; j <= 1024; ++j) rgb[j] = metal_reflectance_rgb(nk, c, j / 1024.0, file);
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<double> r(65);
    for (int j = 0; j <= 64; ++j) r[j] = rgb[16 * j][ch];
    std::tie(m.eta[ch], m.k[ch]) = fit_conductor(r);
  }
  for (int j = 0; j <= 1024; ++j) {
    const double mu = j / 1024.0;
    const Rgb<double> f = fresnel_conductor(mu, m.eta, m.k);
    for (int ch = 0; ch < 3; ++ch)
      if (const double e = std::abs(f[ch] - rgb[j][ch]); e > m.max_error)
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
