// Notebook: how do Beckmann and GGX (Trowbridge-Reitz) compare: their distributions of normals,
// the BRDF lobes they give, and the energy they reflect (directional albedo), at equal alpha,
// at equal peak D(0), and at equal half-maximum width?
//
// Run: cmake --build build --target run_beckmann_vs_ggx
//   or build/notebooks_cpp/beckmann_vs_ggx [output_dir]
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/ggx.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/montecarlo/integrate.hpp"
#include "report.hpp"

using namespace brdfkit;
using notebook::num;

namespace {

constexpr double kDeg = core::kPi / 180;

Vec3<double> normal_at(double theta) {
  return {std::sin(theta), 0, std::cos(theta)};
}
double d_of(Distribution d, double alpha, double theta) {
  const Vec3<double> h = normal_at(theta);
  return d == Distribution::ggx ? ggx_d(h, alpha, alpha) : beckmann_d(h, alpha, alpha);
}

/// theta_h at which D falls to half its peak, by bisection (D / D(0) falls monotonically).
double half_max_angle(Distribution d, double alpha) {
  const double peak = d_of(d, alpha, 0);
  double lo = 0, hi = core::kPi / 2 - 1e-9;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (d_of(d, alpha, mid) > 0.5 * peak ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The GGX alpha whose D has the half-maximum angle of Beckmann at alpha_b.
double ggx_alpha_equal_width(double alpha_b) {
  const double target = half_max_angle(Distribution::beckmann, alpha_b);
  double lo = 1e-4, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (half_max_angle(Distribution::ggx, mid) < target ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

/// ks = 1, F = 1, no diffuse, height-correlated exact Smith, 4 cos_i cos_o: only D and its
/// Smith masking differ.
AnalyticBrdf lobe(Distribution d, double alpha) {
  MaterialParams<double> p;
  p.model = Model::cook_torrance;
  p.kd = Rgb<double>(0);
  p.ks = Rgb<double>(1);
  p.distribution = d;
  p.masking = Masking::smith_correlated;
  p.smith_form = SmithForm::exact;
  p.fresnel = FresnelType::none;
  p.alpha_x = p.alpha_y = alpha;
  update_derived(p);
  return AnalyticBrdf(Material{to_string(d) + " " + num(alpha, 3), p, "", {}, {}});
}

// 1. D by theta_h, log scale
/// Returns the range of GGX alpha / Beckmann alpha at equal half-maximum width.
std::pair<double, double> distributions(notebook::Report& rep) {
  const std::vector<double> alphas{0.1, 0.3, 0.6};
  std::vector<std::vector<std::string>> width_rows;
  std::vector<notebook::Report::Series> ds;
  double ratio_min = 1e300, ratio_max = 0;
  for (const double a : alphas) {
    const double ag = ggx_alpha_equal_width(a);
    ratio_min = std::min(ratio_min, ag / a);
    ratio_max = std::max(ratio_max, ag / a);
    width_rows.push_back({num(a, 3), num(half_max_angle(Distribution::beckmann, a) / kDeg, 4),
                          num(half_max_angle(Distribution::ggx, a) / kDeg, 4), num(ag, 4),
                          num(ag / a, 3)});
    // one colour per alpha; Beckmann solid, GGX at equal alpha dashed, at equal width dotted
    // (the default cycle gave Beckmann a=0.1 and GGX a=0.685 one colour)
    const std::string lc = " lc " + std::to_string(ds.size() / 3 + 1);
    notebook::Report::Series b("Beckmann a=" + num(a, 2), "lines dt 1" + lc),
        g("GGX a=" + num(a, 2), "lines dt 2" + lc),
        w("GGX a=" + num(ag, 3) + " (equal width)", "lines dt 3 lw 2" + lc);
    for (int i = 0; i <= 890; ++i) {
      const double t = i / 10.0 * kDeg;
      b.rows.push_back({i / 10.0, d_of(Distribution::beckmann, a, t)});
      g.rows.push_back({i / 10.0, d_of(Distribution::ggx, a, t)});
      w.rows.push_back({i / 10.0, d_of(Distribution::ggx, ag, t)});
    }
    ds.insert(ds.end(), {b, g, w});
  }
  rep.md() << "## Distributions of normals\n\n";
  rep.plot("d_by_theta",
           "D(theta_h): Beckmann and GGX at equal alpha (= equal D(0)) and GGX at equal "
           "half-maximum width",
           ds, "theta_h (deg)", "D (1/sr)", "set logscale y\nset yrange [1e-6:1e3]");
  rep.table({"alpha", "Beckmann half-max theta_h (deg)", "GGX half-max theta_h (deg)",
             "GGX alpha of equal width", "ratio"},
            width_rows);
  return {ratio_min, ratio_max};
}

// 2. In-plane lobes f cos_i at theta_o = 45 deg and 75 deg, alpha = 0.3
void lobes(notebook::Report& rep) {
  rep.md() << "## Lobes\n\n"
              "f(wi, wo) cos_i for wi in the plane of incidence (negative theta_i: on the "
              "viewer's side), alpha = 0.3 and GGX at the equal-width alpha.\n\n";
  for (const double to : {45.0, 75.0}) {
    const Vec3<double> wo(std::sin(to * kDeg), 0, std::cos(to * kDeg));
    std::vector<notebook::Report::Series> lobes;
    const double a = 0.3, ag = ggx_alpha_equal_width(a);
    for (const auto& [d, al, label] : {std::tuple{Distribution::beckmann, a, "Beckmann a=0.3"},
                                       std::tuple{Distribution::ggx, a, "GGX a=0.3"},
                                       std::tuple{Distribution::ggx, ag, "GGX equal width"}}) {
      const AnalyticBrdf f = lobe(d, al);
      notebook::Report::Series s(label, "lines");
      for (int i = -899; i <= 899; ++i) {
        const double ti = i / 10.0 * kDeg;
        const Vec3<double> wi(-std::sin(ti), 0, std::cos(ti));  // theta_i > 0: mirror side
        s.rows.push_back({i / 10.0, f.eval(wi, wo).x * wi.z});
      }
      lobes.push_back(s);
    }
    rep.plot("lobe_theta_o_" + num(to, 2),
             "f cos_i in the plane of incidence, theta_o = " + num(to, 2) + " deg", lobes,
             "theta_i (deg; mirror direction at +" + num(to, 2) + ")", "f cos_i",
             "set logscale y\nset yrange [1e-4:*]");
  }
}

// 3. Directional albedo by theta_o
void directional_albedo(notebook::Report& rep, std::pair<double, double> ratio) {
  rep.md() << "## Directional albedo\n\n"
              "E(wo) = integral of f(wi, wo) cos_i dwi, the energy the single-scattering model "
              "reflects (the rest is what Smith masking removes: multiple scattering is not "
              "modelled). Error bars: one standard error.\n\n";
  montecarlo::IntegratorOptions o;
  o.samples = 4096;
  o.replicates = 16;
  std::vector<notebook::Report::Series> es;
  std::vector<std::vector<std::string>> rows;
  double gap_min = 1e300, gap_max = -1e300,
         se_max = 0;  // E_ggx - E_beckmann at equal alpha, over all cases
  core::ProgressLine progress_albedo("beckmann_vs_ggx: directional albedo", 4, true);
  for (const double a : {0.1, 0.3, 0.6, 1.0}) {
    progress_albedo.step("alpha " + num(a, 2));
    const double ag = ggx_alpha_equal_width(a);
    const AnalyticBrdf fb = lobe(Distribution::beckmann, a), fg = lobe(Distribution::ggx, a),
                       fw = lobe(Distribution::ggx, ag);
    notebook::Report::Series sb("Beckmann a=" + num(a, 2), "yerrorlines", "1:2:3"),
        sg("GGX a=" + num(a, 2), "yerrorlines", "1:2:3");
    std::vector<std::string> row{num(a, 3)};
    for (int t = 0; t <= 85; t += 5) {
      const Vec3<double> wo(std::sin(t * kDeg), 0, std::cos(t * kDeg));
      o.seed = static_cast<std::uint64_t>(1000 + t);
      const montecarlo::RgbEstimate eb = montecarlo::directional_albedo(fb, wo, o),
                                    eg = montecarlo::directional_albedo(fg, wo, o);
      sb.rows.push_back({double(t), eb.value.x, eb.std_error.x});
      sg.rows.push_back({double(t), eg.value.x, eg.std_error.x});
      gap_min = std::min(gap_min, eg.value.x - eb.value.x);
      gap_max = std::max(gap_max, eg.value.x - eb.value.x);
      se_max = std::max({se_max, eb.std_error.x, eg.std_error.x});
      if (t == 0 || t == 60 || t == 85) {
        const montecarlo::RgbEstimate ew = montecarlo::directional_albedo(fw, wo, o);
        row.push_back(num(eb.value.x, 4) + " +- " + num(eb.std_error.x, 1));
        row.push_back(num(eg.value.x, 4) + " +- " + num(eg.std_error.x, 1));
        row.push_back(num(ew.value.x, 4) + " +- " + num(ew.std_error.x, 1));
      }
    }
    es.insert(es.end(), {sb, sg});
    rows.push_back(row);
  }
  progress_albedo.clear();
  rep.plot("albedo_by_theta_o",
           "Directional albedo E(theta_o), F = 1: Beckmann and GGX at equal alpha", es,
           "theta_o (deg)", "E", "set yrange [0:1.05]");
  rep.table({"alpha", "Beckmann 0 deg", "GGX 0 deg", "GGX equal width 0 deg", "Beckmann 60 deg",
             "GGX 60 deg", "GGX equal width 60 deg", "Beckmann 85 deg", "GGX 85 deg",
             "GGX equal width 85 deg"},
            rows);
  const bool ggx_below = gap_max < 0;
  rep.md() << "Reading: at equal alpha (= equal D(0)) GGX's half-maximum angle is smaller and its "
              "tail longer (first plot), so its lobe has a narrower core with far wider skirts "
              "(the lobe plots). Its albedo is "
           << (ggx_below ? "below" : "not everywhere below")
           << " Beckmann's at every alpha and theta_o computed: E_GGX - E_Beckmann ranges from "
           << num(gap_min, 3) << " to " << num(gap_max, 3) << " (largest standard error "
           << num(se_max, 2) << "). Matched by half-maximum width, GGX takes alpha "
           << num(ratio.first, 3) << " to " << num(ratio.second, 3)
           << " times Beckmann's (table above).\n";
}

}  // namespace

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Beckmann against GGX");
  rep.md()
      << "Question: what changes when a material's distribution of normals is GGX "
         "(Trowbridge-Reitz; Walter et al. 2007, eq. 33) instead of Beckmann (eq. 25), at the "
         "same alpha? Both are normalised (the integral of D(m) (m.n) over the hemisphere is 1), "
         "so both peaks are D(0) = 1 / (pi alpha^2): **equal alpha is equal D(0)**. What differs "
         "is the tail: Beckmann's slopes are Gaussian (RMS slope alpha), GGX's fall as slope^-4 "
         "and have no finite variance. A third matching, equal half-maximum width, gives GGX a "
         "different alpha (computed below).\n\n"
         "Every material here has ks = 1, F = 1, no diffuse part, the height-correlated exact "
         "Smith G of its own distribution and the 4 cos_i cos_o denominator, so only D and its "
         "Smith Lambda differ. D and the lobes are the library's closed forms; the albedos are "
         "`montecarlo::directional_albedo` with the BRDF's own importance sampling "
         "(visible normals), 4096 Owen-scrambled Sobol points x 16 replicates, with the standard "
         "error of each value.\n\n";

  const std::pair<double, double> ratio = distributions(rep);
  lobes(rep);
  directional_albedo(rep, ratio);
  rep.write();
}
