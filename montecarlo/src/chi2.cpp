#include "brdfkit/montecarlo/chi2.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "brdfkit/core/gauss_legendre.hpp"
#include "brdfkit/montecarlo/random.hpp"
#include "brdfkit/montecarlo/special.hpp"

namespace brdfkit::montecarlo {
namespace {

// The lobe-scaled half-vector coordinates: theta_h = 2 atan(c tan(pi t / 2)), c = w / 2.
struct HalfVectorCells {
  double c;
  double theta(double t) const { return 2 * std::atan(c * std::tan(0.5 * core::kPi * t)); }
  double dtheta_dt(double t) const {
    const double u = std::tan(0.5 * core::kPi * t);
    return core::kPi * c * (1 + u * u) / (1 + c * c * u * u);
  }
  /// t of the half vector of (wi, wo); tan(theta_h / 2) = |h_xy| / (1 + h_z).
  double t_of(const Vec3<double>& h) const {
    const double s = std::sqrt(h.x * h.x + h.y * h.y);
    return 2 / core::kPi * std::atan(s / ((1 + h.z) * c));
  }
};

struct CellIntegrator {
  const Brdf& f;
  Vec3<double> wo;
  HalfVectorCells map;
  double abs_tol;

  // density over (t, phi_h): pdf(wi) |dwi/dh| |dh/d(t, phi)| = pdf 4 (wo.h) sin theta_h dtheta/dt
  double density(double t, double phi) const {
    const double th = map.theta(t), st = std::sin(th);
    const Vec3<double> h(st * std::cos(phi), st * std::sin(phi), std::cos(th));
    const double oh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
    if (!(oh > 0)) return 0;
    const Vec3<double> wi = 2 * oh * h - wo;
    return f.pdf(wo, wi) * 4 * oh * st * map.dtheta_dt(t);
  }

  double rule(double t0, double t1, double p0, double p1) const {
    const auto& r = core::GaussLegendre<4>::get();
    double sum = 0;
    for (int i = 0; i < 4; ++i) {
      const double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * r.x[i];
      for (int j = 0; j < 4; ++j)
        sum += r.w[i] * r.w[j] * density(t, 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * r.x[j]);
    }
    return 0.25 * (t1 - t0) * (p1 - p0) * sum;
  }

  // adaptive quadrisection where the pdf is sharp or cut by the horizon
  double integrate(double c0, double c1, double p0, double p1, double coarse, int depth,
                   int min_depth = 0) const {
    const double cm = 0.5 * (c0 + c1), pm = 0.5 * (p0 + p1);
    const double a = rule(c0, cm, p0, pm), b = rule(cm, c1, p0, pm);
    const double c = rule(c0, cm, pm, p1), d = rule(cm, c1, pm, p1);
    const double fine = a + b + c + d;
    if (depth >= std::max(7, min_depth) ||
        (depth >= min_depth && std::abs(fine - coarse) <= std::max(abs_tol, 1e-7 * std::abs(fine))))
      return fine;
    return integrate(c0, cm, p0, pm, a, depth + 1, min_depth) +
           integrate(cm, c1, p0, pm, b, depth + 1, min_depth) +
           integrate(c0, cm, pm, p1, c, depth + 1, min_depth) +
           integrate(cm, c1, pm, p1, d, depth + 1, min_depth);
  }
};

double rel_err(double a, double b) {
  const double s = std::max(std::abs(a), std::abs(b));
  return s > 0 ? std::abs(a - b) / s : 0;
}

/// Pool cells with small expected counts, smallest first: each cell joins the open pool,
/// which closes once it expects min_expected. A pool can therefore end in a large cell
/// (never stands alone below min_expected), and a remainder at the very end joins the last
/// closed pool: a lone pool expecting 0.02 with 2 samples in it (cells cut thinly by the
/// horizon) would otherwise dominate the statistic.
/// Returns the statistic and the number of pools.
std::pair<double, int> pooled_chi2(const std::vector<double>& expected,
                                   const std::vector<double>& observed, double min_expected) {
  const int cells = static_cast<int>(expected.size());
  std::vector<int> order(cells);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
  auto term = [](double ob, double e) { return (ob - e) * (ob - e) / e; };
  double pool_e = 0, pool_o = 0, last_e = 0, last_o = 0, chi2 = 0;
  int used = 0;
  for (int k : order) {
    const double e = expected[k], ob = observed[k];
    if (e <= 0 && ob == 0) continue;
    pool_e += e;
    pool_o += ob;
    if (pool_e >= min_expected) {
      chi2 += term(pool_o, pool_e);
      ++used;
      last_e = pool_e;
      last_o = pool_o;
      pool_e = pool_o = 0;
    }
  }
  if (pool_e > 0) {
    if (used > 0) {
      chi2 += term(last_o + pool_o, last_e + pool_e) - term(last_o, last_e);
    } else {
      chi2 += term(pool_o, pool_e);
      ++used;
    }
  }
  return {chi2, used};
}

/// Draws o.samples from f.sample(wo), counts them per cell (res.observed) and records the
/// largest pdf and weight errors against pdf() and the general composition; false (with
/// res.failure) when sample() returns a valid sample with a non-finite direction or pdf.
template <class CellOf>
bool histogram_samples(const Brdf& f, const Vec3<double>& wo, const Chi2Options& o,
                       const CellOf& cell_of, Chi2Result& res) {
  const bool composed = has_composition(f);
  Pcg32 rng(derive_seed(o.seed, 77));
  for (std::size_t i = 0; i < o.samples; ++i) {
    const BrdfSample s = f.sample(wo, rng.next_2d());
    if (!s.valid) continue;
    if (!std::isfinite(s.wi.x + s.wi.y + s.wi.z) || !(s.pdf > 0) || !std::isfinite(s.pdf)) {
      res.failure = "sample() returned a valid sample with a non-finite direction or pdf";
      return false;
    }
    ++res.valid_samples;
    res.observed[cell_of(s.wi)] += 1;
    const double pdf = f.pdf(wo, s.wi);
    res.max_pdf_error = std::max(res.max_pdf_error, rel_err(s.pdf, pdf));
    // f from the general composition where the BRDF has one: sample() builds its weight from
    // eval(), so comparing with eval() again would be a tautology for brdfkit's own materials.
    const Rgb<double> fv = composed ? f.composition(s.wi, wo) : f.eval(s.wi, wo);
    const Rgb<double> w = pdf > 0 ? fv * (s.wi.z / pdf) : Rgb<double>(0);
    for (int c = 0; c < 3; ++c)
      res.max_weight_error = std::max(res.max_weight_error, rel_err(s.weight[c], w[c]));
  }

  return true;
}

}  // namespace

Chi2Result chi2_test(const Brdf& f, const Vec3<double>& wo, const Chi2Options& o) {
  Chi2Result res;
  const int nc = o.theta_bins, np = o.phi_bins, cells = nc * np;
  const MicrofacetView* view = f.microfacet();
  const HalfVectorCells map{0.5 * (view ? std::min(1.0, view->width()) : 1.0)};
  const double n = static_cast<double>(o.samples);
  res.observed.assign(cells, 0);
  res.expected.assign(cells, 0);
  auto cell_of = [&](const Vec3<double>& wi) {
    Vec3<double> h = wi + wo;
    h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
    double phi = std::atan2(h.y, h.x);
    if (phi < 0) phi += 2 * core::kPi;
    const int ic = std::min(nc - 1, static_cast<int>(map.t_of(h) * nc));
    const int ip = std::min(np - 1, static_cast<int>(phi / (2 * core::kPi) * np));
    return ic * np + ip;
  };

  if (!histogram_samples(f, wo, o, cell_of, res)) return res;

  const CellIntegrator integ{f, wo, map, 1e-3 / n};
  for (int ic = 0; ic < nc; ++ic) {
    const double c0 = static_cast<double>(ic) / nc, c1 = static_cast<double>(ic + 1) / nc;
    for (int ip = 0; ip < np; ++ip) {
      const double p0 = 2 * core::kPi * ip / np, p1 = 2 * core::kPi * (ip + 1) / np;
      const double coarse = integ.rule(c0, c1, p0, p1);
      const double v = integ.integrate(c0, c1, p0, p1, coarse, 0);
      res.pdf_integral += v;
      res.expected[ic * np + ip] = v * n;
    }
  }

  // A sample in a cell the pdf says is empty fails at once, unless the cell is only cut by
  // the horizon so thinly that no quadrature node fell on its live part: such a cell is
  // integrated again with at least 5, then 7 levels of subdivision first.
  for (int k = 0; k < cells; ++k)
    if (res.expected[k] <= 0 && res.observed[k] > 0) {
      const int ic = k / np, ip = k % np;
      const double c0 = static_cast<double>(ic) / nc, c1 = static_cast<double>(ic + 1) / nc;
      const double p0 = 2 * core::kPi * ip / np, p1 = 2 * core::kPi * (ip + 1) / np;
      double v = integ.integrate(c0, c1, p0, p1, 0.0, 0, 5);
      if (!(v > 0)) v = integ.integrate(c0, c1, p0, p1, 0.0, 0, 7);
      res.pdf_integral += v;
      res.expected[k] = v * n;
    }
  for (int k = 0; k < cells; ++k)
    if (res.expected[k] <= 0 && res.observed[k] > 0) {
      res.failure = "a sample fell in a cell where the pdf integrates to 0";
      return res;
    }
  if (res.pdf_integral > 1.001) {
    res.failure = "the pdf integrates to " + std::to_string(res.pdf_integral) + " > 1";
    return res;
  }

  const auto [chi2, used] = pooled_chi2(res.expected, res.observed, o.min_expected);
  res.statistic = chi2;
  res.dof = used - 1;
  if (res.dof < o.min_dof) {
    // the samples fill too few cells for the statistic to test the lobe's shape
    res.inconclusive = true;
    res.p_value = 1;
    res.passed = false;
    res.failure = "only " + std::to_string(res.dof + 1) + " populated cells (needs " +
                  std::to_string(o.min_dof + 1) + "): the shape is untested";
    return res;
  }
  res.p_value = chi2_p_value(chi2, res.dof);
  res.passed = res.p_value >= o.significance;
  return res;
}

}  // namespace brdfkit::montecarlo
