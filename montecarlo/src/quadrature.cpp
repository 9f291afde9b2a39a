#include "brdfkit/montecarlo/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/core/gauss_legendre.hpp"

namespace brdfkit::montecarlo {
namespace {

template <int N>
double square_rule(const std::function<double(const Vec2<double>&)>& g) {
  const auto& r = core::GaussLegendre<N>::get();
  double sum = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      sum += r.w[i] * r.w[j] * g({0.5 * (r.x[i] + 1), 0.5 * (r.x[j] + 1)});
  return 0.25 * sum;
}

double square_rule_n(const std::function<double(const Vec2<double>&)>& g, int n) {
  switch (n) {
    case 8:
      return square_rule<8>(g);
    case 16:
      return square_rule<16>(g);
    case 32:
      return square_rule<32>(g);
    case 64:
      return square_rule<64>(g);
    case 128:
      return square_rule<128>(g);
    default:
      throw std::invalid_argument("square_quadrature: n must be 16, 32, 64 or 128");
  }
}

// Panel edges in theta: geometric toward the pole on the lobe's scale (width), geometric toward
// the horizon on the scale 1/width (a very wide Beckmann lobe piles its mass up at cos ~ 1/alpha),
// and no panel wider than pi/16.
std::vector<double> theta_panels(double width, const std::vector<double>& extra) {
  const double top = 0.5 * core::kPi;
  std::vector<double> b{0.0, top};
  if (width > 0) {
    for (double t = width / 32; t < top; t *= 2) b.push_back(t);
    for (double c = 8 / width; c > 1 / (64 * width) && c > 1e-7; c /= 2)
      if (c < top) b.push_back(top - c);
  }
  for (double t : extra)
    if (t > 0 && t < top) b.push_back(t);
  std::sort(b.begin(), b.end());
  std::vector<double> out{0.0};
  for (std::size_t i = 1; i < b.size(); ++i) {
    const double lo = out.back(), hi = b[i];
    if (hi - lo < 1e-12) continue;
    const int parts = std::max(1, static_cast<int>(std::ceil((hi - lo) / (core::kPi / 16))));
    for (int k = 1; k <= parts; ++k) out.push_back(lo + (hi - lo) * k / parts);
  }
  return out;
}

template <int NT, int NP>
Rgb<double> pole_rule(const std::function<Rgb<double>(const Vec3<double>&)>& g,
                      const std::vector<double>& panels, const PhiBreaks& breaks, int n_trap,
                      int phi_split) {
  const auto& rt = core::GaussLegendre<NT>::get();
  const auto& rp = core::GaussLegendre<NP>::get();
  Rgb<double> total(0);
  for (std::size_t p = 0; p + 1 < panels.size(); ++p) {
    const double a = panels[p], b = panels[p + 1];
    for (int i = 0; i < NT; ++i) {
      const double theta = 0.5 * (a + b) + 0.5 * (b - a) * rt.x[i];
      const double wt = 0.5 * (b - a) * rt.w[i] * std::sin(theta);
      const double st = std::sin(theta), ct = std::cos(theta);
      Rgb<double> ring(0);
      std::vector<double> br = breaks ? breaks(theta) : std::vector<double>{};
      if (br.empty()) {
        for (int k = 0; k < n_trap; ++k) {
          const double phi = 2 * core::kPi * (k + 0.5) / n_trap;
          ring += g({st * std::cos(phi), st * std::sin(phi), ct});
        }
        ring *= 2 * core::kPi / n_trap;
      } else {
        for (double& x : br)
          x = std::fmod(std::fmod(x, 2 * core::kPi) + 2 * core::kPi, 2 * core::kPi);
        std::sort(br.begin(), br.end());
        br.push_back(br.front() + 2 * core::kPi);
        for (std::size_t q = 0; q + 1 < br.size(); ++q)
          for (int part = 0; part < phi_split; ++part) {
            const double pa = br[q] + (br[q + 1] - br[q]) * part / phi_split;
            const double pb = br[q] + (br[q + 1] - br[q]) * (part + 1) / phi_split;
            if (pb - pa <= 0) continue;
            for (int k = 0; k < NP; ++k) {
              const double phi = 0.5 * (pa + pb) + 0.5 * (pb - pa) * rp.x[k];
              ring += g({st * std::cos(phi), st * std::sin(phi), ct}) * (0.5 * (pb - pa) * rp.w[k]);
            }
          }
      }
      total += ring * wt;
    }
  }
  return total;
}

// phi_h where wi = reflect(wo, h) crosses the horizon: wi.z = 2 (wo.h) h.z - wo.z = 0.
std::vector<double> horizon_breaks(const Vec3<double>& wo, double theta_h) {
  const double st = std::sin(theta_h), ct = std::cos(theta_h);
  const double so = std::sqrt(wo.x * wo.x + wo.y * wo.y);
  if (so <= 1e-15 || st <= 1e-15) return {};
  const double c = (wo.z / (2 * ct) - wo.z * ct) / (so * st);
  if (!(c > -1 && c < 1)) return {};
  const double phi_o = std::atan2(wo.y, wo.x), d = std::acos(c);
  return {phi_o - d, phi_o + d};
}

RgbEstimate reflection_quadrature(const std::function<Rgb<double>(const Vec3<double>&)>& g,
                                  const Vec3<double>& fixed, double width) {
  auto in_h = [&](const Vec3<double>& h) -> Rgb<double> {
    const Vec3<double> w = reflect_about(fixed, h);
    const double fh = fixed.x * h.x + fixed.y * h.y + fixed.z * h.z;
    if (w.z <= 0 || fh <= 0) return Rgb<double>(0);
    return g(w) * (w.z * 4 * fh);
  };
  // The cut wi.z = 0 spans theta_h from (pi/2 - theta)/2 (h tilted away from the fixed
  // direction) to (pi/2 + theta)/2 (tilted toward it); in between, phi breakpoints follow it.
  const double t = std::acos(std::clamp(fixed.z, -1.0, 1.0));
  return pole_quadrature(in_h, width, [&](double th) { return horizon_breaks(fixed, th); },
                         {(0.5 * core::kPi - t) / 2, (0.5 * core::kPi + t) / 2});
}

}  // namespace

Estimate square_quadrature(const std::function<double(const Vec2<double>&)>& g, int n) {
  const double fine = square_rule_n(g, n), coarse = square_rule_n(g, n / 2);
  return {fine, std::abs(fine - coarse), static_cast<std::size_t>(n) * n};
}

RgbEstimate pole_quadrature(const std::function<Rgb<double>(const Vec3<double>&)>& g, double width,
                            const PhiBreaks& breaks, const std::vector<double>& theta_breaks,
                            int refine) {
  std::vector<double> panels = theta_panels(width, theta_breaks);
  const int split = 1 << std::clamp(refine, 0, 8);
  if (split > 1) {
    std::vector<double> fine_panels{panels.front()};
    for (std::size_t p = 0; p + 1 < panels.size(); ++p)
      for (int k = 1; k <= split; ++k)
        fine_panels.push_back(panels[p] + (panels[p + 1] - panels[p]) * k / split);
    panels = std::move(fine_panels);
  }
  const Rgb<double> fine = pole_rule<16, 32>(g, panels, breaks, 256 * split, split);
  const Rgb<double> coarse = pole_rule<8, 16>(g, panels, breaks, 128 * split, split);
  RgbEstimate e;
  e.value = fine;
  for (int c = 0; c < 3; ++c) e.std_error[c] = std::abs(fine[c] - coarse[c]);
  e.n = (panels.size() - 1) * 16 * 256 * static_cast<std::size_t>(split);
  return e;
}

RgbEstimate albedo_quadrature(const Brdf& f, const Vec3<double>& wo, double width) {
  return reflection_quadrature([&](const Vec3<double>& wi) { return f.eval(wi, wo); }, wo, width);
}

RgbEstimate energy_quadrature(const Brdf& f, const Vec3<double>& wi, double width) {
  return reflection_quadrature([&](const Vec3<double>& wo) { return f.eval(wi, wo); }, wi, width);
}

}  // namespace brdfkit::montecarlo
