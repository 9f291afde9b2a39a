// Notebook: what does the property-check suite say about the course notes' forms of
// Cook-Torrance and about their physically correct counterparts, side by side?
//
// Run: cmake --build build --target run_property_checks
#include <cmath>
#include <functional>
#include <iterator>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/montecarlo/chi2.hpp"
#include "brdfkit/montecarlo/special.hpp"
#include "mutants.hpp"
#include "report.hpp"

using namespace brdfkit;
using namespace brdfkit::montecarlo;
using notebook::num;

using test_support::Factor;
using test_support::ScaledView;
using test_support::WeightScaled;

// The smallest defect in 1e-1, 1e-2, ..., 1e-13 that `fails` still rejects (each rejects
// all larger ones too, checked on the way down); "none" if even 1e-1 passes.
std::string smallest_caught(const std::function<bool(double)>& fails) {
  std::string smallest = "none";
  for (int e = 1; e <= 13; ++e) {
    const double d = std::pow(10.0, -e);
    if (!fails(d)) break;
    smallest = "1e-" + std::to_string(e);
  }
  return smallest;
}

void power_section(notebook::Report& rep) {
  rep.md() << "## Check power: the smallest defect each check catches\n\n"
              "Each check is run on a correct material with a one-parameter defect of size d added "
              "(the mutant column). The deterministic checks (random pairs with a fixed seed, "
              "quadratures) catch a defect or not, so their row gives the smallest d in decades "
              "1e-1 ... 1e-13 that fails; the statistical checks are run over seeds and their rows "
              "give the rejection rate. Materials: Beckmann alpha 0.3 with correlated Smith and a "
              "dielectric (iso), its 0.3 x 0.1 anisotropic twin (aniso), copper with the V-cavity "
              "(the fused path).\n\n";
  CheckOptions o;
  o.samples = 1 << 17;
  const std::string base =
      R"({"model":"cook_torrance","distribution":"beckmann","masking":"smith_correlated",
    "fresnel":{"type":"dielectric","eta":1.5},"kd":0.2,"ks":0.8,)";
  const AnalyticBrdf iso(parse_material(base + R"("alpha":0.3})", "iso"));
  const AnalyticBrdf aniso(parse_material(base + R"("alpha_x":0.3,"alpha_y":0.1})", "aniso"));
  const AnalyticBrdf copper(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/copper_v_cavity.json"));
  std::vector<std::vector<std::string>> rows;
  core::ProgressLine progress_rows("property_checks: the mutants' smallest defects", 8, true);
  auto row = [&](const std::string& check, const std::string& mutant,
                 const std::function<bool(double)>& fails) {
    progress_rows.step(check + ", " + mutant);
    rows.push_back({check, mutant, smallest_caught(fails)});
  };
  row("reciprocity", "f x (1 + d (cos_i - cos_o)), iso", [&](double d) {
    return !check_reciprocity(Factor(iso, [d](auto& a, auto& b) { return 1 + d * (a.z - b.z); }), o)
                .passed;
  });
  row("composition", "fused Beckmann + V-cavity specular x (1 - d), copper", [&](double d) {
    return !check_composition(test_support::SpecularScaled(copper, 1 - d), o).passed;
  });
  row("isotropy", "f x (1 + d (wi.x + wo.x)), iso", [&](double d) {
    return !check_isotropy(Factor(iso, [d](auto& a, auto& b) { return 1 + d * (a.x + b.x); }), o)
                .passed;
  });
  row("anisotropic_symmetry", "tangent frame rotated by d rad, aniso", [&](double d) {
    return !check_anisotropic_symmetry(test_support::RotatedFrame(aniso, d), o).passed;
  });
  row("anisotropic_symmetry", "f x (1 + d (wi.x + wo.x)), aniso", [&](double d) {
    return !check_anisotropic_symmetry(test_support::OddInX(aniso, d), o).passed;
  });
  row("d_normalization", "D x (1 + d), iso",
      [&](double d) { return !check_d_normalization(ScaledView(iso, d, 0), o).passed; });
  row("white_furnace", "G1 x (1 - d), iso",
      [&](double d) { return !check_white_furnace(ScaledView(iso, 0, d), o).passed; });
  row("sample_weights", "sample() weight x (1 + d), iso",
      [&](double d) { return !check_sampling(WeightScaled(iso, d), o).second.passed; });
  progress_rows.clear();
  rep.table({"check", "mutant", "smallest d caught"}, rows);

  // energy: a BRDF with exactly known energy E = 1 + d and a nonzero sampling variance; the
  // check decides from its interval, so each run ends in FAIL, pass or inconclusive
  {
    CheckOptions e = o;
    e.energy_theta_deg = {30};
    const double st = e.albedo_sigma;
    notebook::Report::Series fail("FAIL", "linespoints", "1:2"), pass("pass", "linespoints", "1:2"),
        open("inconclusive", "linespoints", "1:2");
    std::vector<std::vector<std::string>> er;
    const int seeds = 200;
    core::ProgressLine progress_energy("property_checks: energy at E = bound + k sigma", 9, true);
    for (double k : {-4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0}) {
      progress_energy.step("k = " + num(k, 2));
      int failed = 0, passed = 0, inconclusive = 0;
      std::size_t samples = 0;
      for (int seed = 1; seed <= seeds; ++seed) {
        e.seed = static_cast<std::uint64_t>(seed);
        // d = 0 is E = 1 + 1e-6, the bound itself: the worst case for a false FAIL
        const double energy = 1 + 1e-6 + k * st;
        const CheckResult r = check_energy(test_support::KnownEnergy(energy), e);
        failed += !r.passed && !r.inconclusive;
        passed += r.passed;
        inconclusive += r.inconclusive;
        samples += r.samples;
      }
      fail.rows.push_back({k, static_cast<double>(failed) / seeds});
      pass.rows.push_back({k, static_cast<double>(passed) / seeds});
      open.rows.push_back({k, static_cast<double>(inconclusive) / seeds});
      const std::string wrong = k > 0             ? std::to_string(passed)
                                : k < 0 || k == 0 ? std::to_string(failed)
                                                  : "";
      er.push_back({num(k, 2) + " sigma_target", std::to_string(failed), std::to_string(passed),
                    std::to_string(inconclusive), wrong,
                    num(static_cast<double>(samples) / seeds, 3)});
    }
    progress_energy.clear();
    rep.md() << "### energy\n\nKnownEnergy(E), E = 1 + 1e-6 + d (the bound plus d), sigma_target = "
             << num(st, 2) << " (`--sigma`), " << seeds
             << " seeds per row, one incidence angle (k = " << num(energy_quantile(e), 3)
             << ": Sidak over 1 angle, union bound over 3 channels and " << energy_looks(e)
             << " looks). Each run samples until its interval [E - k sigma, E + k sigma] is "
                "decided against the bound, or sigma reaches "
             << num(energy_sigma_required(e), 3)
             << ". A wrong decision is a FAIL at d <= 0 or a pass at d > 0; the stated rate is "
                "at most 0.01 per check.\n\n";
    rep.table({"d", "FAIL", "pass", "inconclusive", "wrong decisions", "samples per run"}, er);
    rep.plot("power_energy",
             "energy check: share of runs that FAIL, pass or are inconclusive, against d (in "
             "sigma_target)",
             {fail, pass, open}, "(E - bound) / sigma_target", "share of runs",
             "set yrange [0:1.05]");
  }
  // chi2: shape defects that integrate to 1, so only the statistic can see them, for every
  // sampler (Beckmann and GGX, D-sampling and visible normals)
  {
    const auto lobe_json = [](const char* d, double alpha) {
      return std::string(R"({"model":"cook_torrance","distribution":")") + d + R"(","alpha":)" +
             std::to_string(alpha) + R"(,"masking":"smith_correlated","fresnel":{"type":"none"}})";
    };
    Chi2Options co;
    co.samples = 1 << 17;
    co.significance = sidak(0.01, 3);  // as in the suite: 3 directions
    const Vec3<double> wo(std::sin(1.0) * std::cos(0.7), std::sin(1.0) * std::sin(0.7),
                          std::cos(1.0));
    struct Sampler {
      const char* d;
      SpecularSampling s;
      const char* name;
    };
    const Sampler samplers[] = {{"beckmann", SpecularSampling::d, "Beckmann, D"},
                                {"beckmann", SpecularSampling::visible, "Beckmann, visible"},
                                {"ggx", SpecularSampling::d, "GGX, D"},
                                {"ggx", SpecularSampling::visible, "GGX, visible"}};
    const double defects[] = {0.0, 0.005, 0.01, 0.02, 0.03, 0.05};
    const int seeds = 20;
    std::vector<notebook::Report::Series> series;
    std::vector<std::vector<std::string>> cr(std::size(defects));
    for (std::size_t k = 0; k < std::size(defects); ++k) cr[k].push_back(num(defects[k], 3));
    std::vector<std::string> header{"defect d"};
    core::ProgressLine progress_chi2("property_checks: chi2 power", std::size(samplers), true);
    for (const Sampler& sm : samplers) {
      progress_chi2.step(sm.name);
      const AnalyticBrdf lobe(parse_material(lobe_json(sm.d, 0.3), "lobe"), sm.s);
      notebook::Report::Series wide(std::string(sm.name) + ": alpha (1 + d)", "linespoints", "1:2"),
          skew(std::string(sm.name) + ": skew +- d", "linespoints", "1:2");
      for (std::size_t k = 0; k < std::size(defects); ++k) {
        const double d = defects[k];
        const AnalyticBrdf sampler(parse_material(lobe_json(sm.d, 0.3 * (1 + d)), "s"), sm.s);
        const test_support::SampledFrom a(lobe, sampler);
        const test_support::SkewedPdf b(lobe, d);
        int ra = 0, rb = 0;
        for (int seed = 1; seed <= seeds; ++seed) {
          co.seed = static_cast<std::uint64_t>(seed);
          ra += !chi2_test(a, wo, co).passed;
          rb += !chi2_test(b, wo, co).passed;
        }
        wide.rows.push_back({d, static_cast<double>(ra) / seeds});
        skew.rows.push_back({d, static_cast<double>(rb) / seeds});
        cr[k].push_back(std::to_string(ra) + " / " + std::to_string(seeds));
        cr[k].push_back(std::to_string(rb) + " / " + std::to_string(seeds));
      }
      header.push_back(std::string(sm.name) + ": alpha (1 + d)");
      header.push_back(std::string(sm.name) + ": skew +- d");
      series.push_back(wide);
      series.push_back(skew);
    }
    progress_chi2.clear();
    rep.md() << "### chi2\n\nEvery sampler (Beckmann and GGX, D-sampling and visible normals), "
                "alpha 0.3, theta_o 57 deg, 2^17 samples, significance 0.01 / 3 (Sidak, as in "
                "the suite); rejections in 20 seeds. Both defects leave the pdf's integral "
                "unchanged, so the normalisation test cannot see them.\n\n";
    rep.table(header, cr);
    rep.plot("power_chi2", "chi2: rejection rate against the size of a shape defect", series,
             "defect d", "rejection rate",
             "set yrange [0:1.05]\nset logscale x 10\nset xrange [0.002:0.06]\nset key inside "
             "top left font ',9'");
  }
}

struct Pair {
  std::string question, course_name, course, physical_name, physical;
};

/// One pair of the notes' form and the physical one: both check reports side by side, and
/// their energy curves appended to `curves` (pair_index: its colour).
void pair_section(notebook::Report& rep, const Pair& p, int pair_index, const CheckOptions& opt,
                  std::vector<notebook::Report::Series>& curves) {
  rep.md() << "## " << p.question << "\n\n";
  std::vector<std::vector<std::string>> rows;
  const AnalyticBrdf a(parse_material(p.course, p.course_name)),
      b(parse_material(p.physical, p.physical_name));
  const CheckReport ra = run_checks(a, opt), rb = run_checks(b, opt);
  for (std::size_t i = 0; i < ra.checks.size(); ++i) {
    auto cell = [](const CheckResult& c) {
      if (c.skipped) return std::string("skipped");
      std::string s = (c.passed ? "pass " : "**FAIL** ") + num(c.value, 6);
      if (c.std_error > 0) s += " +- " + num(c.std_error, 2);
      s += " (threshold " + num(c.threshold, 3) + ")";
      if (!c.expected_pass) s += c.ok() ? ", expected" : ", UNEXPECTED";
      return s;
    };
    rows.push_back({ra.checks[i].name, cell(ra.checks[i]), cell(rb.checks[i])});
  }
  rep.table({"check", p.course_name, p.physical_name}, rows);
  rep.md() << "Verdict: " << p.course_name << " " << (ra.ok() ? "passes" : "fails") << ", "
           << p.physical_name << " " << (rb.ok() ? "passes" : "fails") << " (" << num(ra.seconds, 3)
           << " s and " << num(rb.seconds, 3) << " s).\n\n";
  // labelled by the pair's own names (a name's ".05" is not a file extension: the material's
  // name from parse_material() read "lambert_1.05" and "lambert_1.0" both as "lambert_1");
  // one colour per pair, the course's form solid and the physical one dashed
  for (int k = 0; k < 2; ++k) {
    const CheckReport& r = k == 0 ? ra : rb;
    notebook::Report::Series s(k == 0 ? p.course_name : p.physical_name,
                               "yerrorlines lc " + std::to_string(pair_index) + " dt " +
                                   std::to_string(k + 1) + " pt " +
                                   std::to_string(2 * pair_index + k),
                               "1:2:3");
    for (const auto& e : r.energy_curve)
      s.rows.push_back({e.theta_deg, e.energy.value.x, e.energy.std_error.x});
    curves.push_back(s);
  }
}

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Property checks: the course notes' forms against the physical forms");
  rep.md()
      << "Question: where the course notes simplify Cook-Torrance, which property breaks, by how "
         "much, and does the physically correct form pass? Every row runs the full suite "
         "(`run_checks`, the same as `brdfkit check`) with its default options (seed 1, 2^17 "
         "samples, albedo sigma 1e-4).\n\n";
  const std::string ct = R"("model":"cook_torrance","ks":1,"kd":0,)";
  const std::vector<Pair> pairs{
      {"Schlick at V.N (notes) or at H.L", "schlick_n_dot_wo",
       "{" + ct +
           R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"n_dot_wo"}})",
       "schlick_h_dot_wi",
       "{" + ct +
           R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"h_dot_wi"}})"},
      {"pi (notes) or 4 in the denominator, alpha 0.05, F = 1", "denominator_pi",
       "{" + ct +
           R"("distribution":"beckmann","alpha":0.05,"masking":"v_cavity","fresnel":{"type":"none"},"denominator":"pi"})",
       "denominator_4",
       "{" + ct +
           R"("distribution":"beckmann","alpha":0.05,"masking":"v_cavity","fresnel":{"type":"none"},"denominator":"4"})"},
      {"the notes' whole model, and the same terms with H.L and 4", "notes_cook_torrance",
       "{" + ct +
           R"("distribution":"gaussian","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"schlick","eta":1.5,"cosine":"n_dot_wo"},"denominator":"pi"})",
       "notes_terms_physical",
       "{" + ct +
           R"("distribution":"gaussian","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"schlick","eta":1.5,"cosine":"h_dot_wi"},"denominator":"4"})"},
      {"Lambert above and at albedo 1", "lambert_1.05", R"({"model":"lambert","kd":1.05})",
       "lambert_1.0", R"({"model":"lambert","kd":1.0})"},
      {"anisotropic Beckmann against isotropic", "beckmann_0.3x0.08",
       "{" + ct +
           R"("distribution":"beckmann","alpha_x":0.3,"alpha_y":0.08,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})",
       "beckmann_0.3",
       "{" + ct +
           R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})"},
      {"the notes' Gaussian D with Beckmann's Smith G, or with the V-cavity", "gaussian_smith",
       "{" + ct +
           R"("distribution":"gaussian","alpha":0.5,"masking":"smith_correlated","fresnel":{"type":"none"}})",
       "gaussian_vcavity",
       "{" + ct +
           R"("distribution":"gaussian","alpha":0.5,"masking":"v_cavity","fresnel":{"type":"none"}})"},
  };
  CheckOptions opt;
  std::vector<notebook::Report::Series> curves;
  int pair_index = 0;
  core::ProgressLine progress_pairs("property_checks: the course notes' forms", pairs.size(), true);
  for (const Pair& p : pairs) {
    progress_pairs.step(p.course_name);
    pair_section(rep, p, ++pair_index, opt, curves);
  }
  progress_pairs.clear();
  rep.plot("energy_curves", "Energy reflected for light from theta (red channel), +- sigma", curves,
           "theta (deg)", "integral of f cos dwo",
           "set yrange [0:1.35]\nset arrow from 0,1 to 89,1 nohead dt 2");
  rep.md()
      << "The pi denominator is 4/pi = 1.27 too bright: with F = 1 at low alpha it reflects 1.27 "
         "times "
         "the incident energy. Schlick at V.N makes f(wi, wo) != f(wo, wi) by up to 95%; its "
         "energy "
         "stays below 1 only because f0 = 0.04 is small. Beckmann's Smith masking paired with the "
         "Gaussian D is a mismatched microsurface: the weak white furnace measures the mismatch "
         "directly, while the V-cavity masking is a valid partner for any D.\n";
  power_section(rep);
  rep.write();
}
