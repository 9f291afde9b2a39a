#include "brdfkit/montecarlo/chi2.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "brdfkit/gauss_legendre.hpp"
#include "brdfkit/montecarlo/random.hpp"
#include "brdfkit/montecarlo/special.hpp"

namespace brdfkit::montecarlo {
namespace {

struct CellIntegrator {
  const Brdf& f;
  Vec3<double> wo;
  double abs_tol;

  double rule(double c0, double c1, double p0, double p1) const {
    const auto& r = GaussLegendre<4>::get();
    double sum = 0;
    for (int i = 0; i < 4; ++i) {
      const double c = 0.5 * (c0 + c1) + 0.5 * (c1 - c0) * r.x[i];
      const double s = std::sqrt(std::max(0.0, 1 - c * c));
      for (int j = 0; j < 4; ++j) {
        const double phi = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * r.x[j];
        sum += r.w[i] * r.w[j] * f.pdf(wo, {s * std::cos(phi), s * std::sin(phi), c});
      }
    }
    return 0.25 * (c1 - c0) * (p1 - p0) * sum;
  }

  // dw = d(cos theta) d(phi); adaptive quadrisection where the pdf is sharp.
  double integrate(double c0, double c1, double p0, double p1, double coarse, int depth) const {
    const double cm = 0.5 * (c0 + c1), pm = 0.5 * (p0 + p1);
    const double a = rule(c0, cm, p0, pm), b = rule(cm, c1, p0, pm);
    const double c = rule(c0, cm, pm, p1), d = rule(cm, c1, pm, p1);
    const double fine = a + b + c + d;
    if (depth >= 7 || std::abs(fine - coarse) <= std::max(abs_tol, 1e-7 * std::abs(fine)))
      return fine;
    return integrate(c0, cm, p0, pm, a, depth + 1) + integrate(cm, c1, p0, pm, b, depth + 1) +
           integrate(c0, cm, pm, p1, c, depth + 1) + integrate(cm, c1, pm, p1, d, depth + 1);
  }
};

double rel_err(double a, double b) {
  const double s = std::max(std::abs(a), std::abs(b));
  return s > 0 ? std::abs(a - b) / s : 0;
}

}  // namespace

Chi2Result chi2_test(const Brdf& f, const Vec3<double>& wo, const Chi2Options& o) {
  Chi2Result res;
  const int nc = o.cos_bins, np = o.phi_bins, cells = nc * np;
  const double n = static_cast<double>(o.samples);
  res.observed.assign(cells, 0);
  res.expected.assign(cells, 0);
  auto cell_of = [&](const Vec3<double>& w) {
    const double c = std::clamp(w.z, -1.0, 1.0);
    double phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * math::kPi;
    const int ic = std::min(nc - 1, static_cast<int>((c + 1) * 0.5 * nc));
    const int ip = std::min(np - 1, static_cast<int>(phi / (2 * math::kPi) * np));
    return ic * np + ip;
  };

  const MicrofacetView* reference = f.microfacet();
  if (reference && std::isnan(reference->composed({0, 0, 1}, {0, 0, 1}).x)) reference = nullptr;
  Pcg32 rng(derive_seed(o.seed, 77));
  for (std::size_t i = 0; i < o.samples; ++i) {
    const BrdfSample s = f.sample(wo, rng.next_2d());
    if (!s.valid) continue;
    if (!std::isfinite(s.wi.x + s.wi.y + s.wi.z) || !(s.pdf > 0) || !std::isfinite(s.pdf)) {
      res.failure = "sample() returned a valid sample with a non-finite direction or pdf";
      return res;
    }
    ++res.valid_samples;
    res.observed[cell_of(s.wi)] += 1;
    const double pdf = f.pdf(wo, s.wi);
    res.max_pdf_error = std::max(res.max_pdf_error, rel_err(s.pdf, pdf));
    // f from the general composition where the BRDF has one: sample() builds its weight from
    // eval(), so comparing with eval() again would be a tautology for brdfkit's own materials.
    const Rgb<double> fv = reference ? reference->composed(s.wi, wo) : f.eval(s.wi, wo);
    const Rgb<double> w = pdf > 0 ? fv * (s.wi.z / pdf) : Rgb<double>(0);
    for (int c = 0; c < 3; ++c) res.max_weight_error = std::max(res.max_weight_error, rel_err(s.weight[c], w[c]));
  }

  const CellIntegrator integ{f, wo, 1e-3 / n};
  for (int ic = 0; ic < nc; ++ic) {
    const double c0 = -1 + 2.0 * ic / nc, c1 = -1 + 2.0 * (ic + 1) / nc;
    for (int ip = 0; ip < np; ++ip) {
      const double p0 = 2 * math::kPi * ip / np, p1 = 2 * math::kPi * (ip + 1) / np;
      const double coarse = integ.rule(c0, c1, p0, p1);
      const double v = integ.integrate(c0, c1, p0, p1, coarse, 0);
      res.pdf_integral += v;
      res.expected[ic * np + ip] = v * n;
    }
  }

  // A sample in a cell the pdf says is empty fails at once.
  for (int k = 0; k < cells; ++k)
    if (res.expected[k] <= 0 && res.observed[k] > 0) {
      res.failure = "a sample fell in a cell where the pdf integrates to 0";
      return res;
    }
  if (res.pdf_integral > 1.001) {
    res.failure = "the pdf integrates to " + std::to_string(res.pdf_integral) + " > 1";
    return res;
  }

  // Pool cells with small expected counts, smallest first.
  std::vector<int> order(cells);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return res.expected[a] < res.expected[b]; });
  double pool_e = 0, pool_o = 0, chi2 = 0;
  int used = 0;
  for (int k : order) {
    const double e = res.expected[k], ob = res.observed[k];
    if (e <= 0 && ob == 0) continue;
    if (e < o.min_expected) {
      pool_e += e;
      pool_o += ob;
      if (pool_e >= o.min_expected) {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        ++used;
        pool_e = pool_o = 0;
      }
      continue;
    }
    chi2 += (ob - e) * (ob - e) / e;
    ++used;
  }
  if (pool_e > 0) {
    chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    ++used;
  }
  res.statistic = chi2;
  res.dof = used - 1;
  if (res.dof < 1) {
    // Everything in one cell (a lobe narrower than a cell): no test is possible.
    res.failure = "";
    res.p_value = 1;
    res.passed = true;
    return res;
  }
  res.p_value = chi2_p_value(chi2, res.dof);
  res.passed = res.p_value >= o.significance;
  return res;
}

}  // namespace brdfkit::montecarlo
