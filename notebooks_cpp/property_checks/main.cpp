// Notebook: what does the property-check suite say about the course notes' forms of
// Cook-Torrance and about their physically correct counterparts, side by side?
//
// Run: cmake --build build --target run_property_checks
#include <cmath>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "report.hpp"

using namespace brdfkit;
using namespace brdfkit::montecarlo;
using notebook::num;

struct Pair {
  std::string question, course_name, course, physical_name, physical;
};

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Property checks: the course notes' forms against the physical forms");
  rep.md() << "Question: where the course notes simplify Cook-Torrance, which property breaks, by how "
              "much, and does the physically correct form pass? Every row runs the full suite "
              "(`run_checks`, the same as `brdfkit check`) with its default options (seed 1, 2^17 "
              "samples, albedo sigma 1e-4).\n\n";
  const std::string ct = R"("model":"cook_torrance","ks":1,"kd":0,)";
  const std::vector<Pair> pairs{
      {"Schlick at V.N (notes) or at H.L", "schlick_n_dot_wo",
       "{" + ct + R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"n_dot_wo"}})",
       "schlick_h_dot_wi",
       "{" + ct + R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"h_dot_wi"}})"},
      {"pi (notes) or 4 in the denominator, alpha 0.05, F = 1", "denominator_pi",
       "{" + ct + R"("distribution":"beckmann","alpha":0.05,"masking":"v_cavity","fresnel":{"type":"none"},"denominator":"pi"})",
       "denominator_4",
       "{" + ct + R"("distribution":"beckmann","alpha":0.05,"masking":"v_cavity","fresnel":{"type":"none"},"denominator":"4"})"},
      {"the notes' whole model, and the same terms with H.L and 4", "notes_cook_torrance",
       "{" + ct + R"("distribution":"gaussian","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"schlick","eta":1.5,"cosine":"n_dot_wo"},"denominator":"pi"})",
       "notes_terms_physical",
       "{" + ct + R"("distribution":"gaussian","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"schlick","eta":1.5,"cosine":"h_dot_wi"},"denominator":"4"})"},
      {"Lambert above and at albedo 1", "lambert_1.05", R"({"model":"lambert","kd":1.05})", "lambert_1.0",
       R"({"model":"lambert","kd":1.0})"},
      {"anisotropic Beckmann against isotropic", "beckmann_0.3x0.08",
       "{" + ct + R"("distribution":"beckmann","alpha_x":0.3,"alpha_y":0.08,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})",
       "beckmann_0.3",
       "{" + ct + R"("distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})"},
      {"the notes' Gaussian D with Beckmann's Smith G, or with the V-cavity", "gaussian_smith",
       "{" + ct + R"("distribution":"gaussian","alpha":0.5,"masking":"smith_correlated","fresnel":{"type":"none"}})",
       "gaussian_vcavity",
       "{" + ct + R"("distribution":"gaussian","alpha":0.5,"masking":"v_cavity","fresnel":{"type":"none"}})"},
  };
  CheckOptions opt;
  std::vector<notebook::Report::Series> curves;
  for (const Pair& p : pairs) {
    rep.md() << "## " << p.question << "\n\n";
    std::vector<std::vector<std::string>> rows;
    const AnalyticBrdf a(parse_material(p.course, p.course_name)), b(parse_material(p.physical, p.physical_name));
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
    for (const auto* r : {&ra, &rb}) {
      notebook::Report::Series s(r->brdf, "yerrorlines", "1:2:3");
      for (const auto& e : r->energy_curve) s.rows.push_back({e.theta_deg, e.energy.value.x, e.energy.std_error.x});
      curves.push_back(s);
    }
  }
  rep.plot("energy_curves", "Energy reflected for light from theta (red channel), +- sigma", curves,
           "theta (deg)", "integral of f cos dwo", "set yrange [0:1.35]\nset arrow from 0,1 to 89,1 nohead dt 2");
  rep.md() << "The pi denominator is 4/pi = 1.27 too bright: with F = 1 at low alpha it reflects 1.27 times "
              "the incident energy. Schlick at V.N makes f(wi, wo) != f(wo, wi) by up to 95%; its energy "
              "stays below 1 only because f0 = 0.04 is small. Beckmann's Smith masking paired with the "
              "Gaussian D is a mismatched microsurface: the weak white furnace measures the mismatch "
              "directly, while the V-cavity masking is a valid partner for any D.\n";
  rep.write();
}
