// Notebook: how far is Schlick's approximation from the exact Fresnel equations, by angle, for
// glass, water and measured metals, and what does the exact form cost?
//
// Run: cmake --build build --target run_fresnel_exact_vs_schlick
//   or build/notebooks_cpp/fresnel_exact_vs_schlick [output_dir]
#include <cmath>
#include <string>
#include <vector>

#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/dielectric.hpp"
#include "brdfkit/fresnel/nk_table.hpp"
#include "brdfkit/fresnel/schlick.hpp"
#include "report.hpp"

using namespace brdfkit;
using notebook::num;

struct Interface {
  std::string name;
  double eta, k;  // k = 0: dielectric
  double exact(double c) const {
    return k == 0 ? fresnel_dielectric(c, eta) : fresnel_conductor(c, eta, k);
  }
  double f0() const { return exact(1.0); }
};

// 1. Curves for the two dielectrics.
void dielectric_curves(notebook::Report& rep, const std::vector<Interface>& all) {
  std::vector<notebook::Report::Series> curves;
  for (int i = 0; i < 2; ++i) {
    notebook::Report::Series ex(all[i].name + " exact", "lines"),
        sc(all[i].name + " Schlick", "lines");
    for (int d = 0; d <= 900; ++d) {
      const double t = d / 10.0, c = std::cos(t * M_PI / 180);
      ex.rows.push_back({t, all[i].exact(c)});
      sc.rows.push_back({t, fresnel_schlick(c, all[i].f0())});
    }
    curves.push_back(ex);
    curves.push_back(sc);
  }
  rep.plot("dielectric_curves", "Reflectance of glass and water: exact and Schlick", curves,
           "angle of incidence (deg)", "F", "set yrange [0:1]");
}

// 2. Errors by angle for everything, and the table.
void errors_by_angle(notebook::Report& rep, const std::vector<Interface>& all) {
  std::vector<notebook::Report::Series> errs;
  std::vector<std::vector<std::string>> rows;
  std::string good, fair, poor;
  for (const auto& m : all) {
    notebook::Report::Series e(m.name, "lines");
    double worst = 0, at = 0, worst_rel = 0, rms = 0;  // worst: max |error|
    const int n = 9000;
    for (int d = 0; d <= n; ++d) {
      const double t = 90.0 * d / n, c = std::cos(t * M_PI / 180);
      const double ex = m.exact(c), err = fresnel_schlick(c, m.f0()) - ex;
      e.rows.push_back({t, err});
      if (std::abs(err) > worst) worst = std::abs(err), at = t;
      if (ex > 0) worst_rel = std::max(worst_rel, std::abs(err) / ex);
    }
    for (int i = 0; i < 10000; ++i) {  // RMS over cos theta uniform in [0, 1]
      const double c = (i + 0.5) / 10000;
      rms += std::pow(fresnel_schlick(c, m.f0()) - m.exact(c), 2);
    }
    errs.push_back(e);
    rows.push_back({m.name, num(m.f0(), 4), num(worst, 3), num(at, 3),
                    num(std::sqrt(rms / 10000), 3), num(100 * worst_rel, 3) + "%"});
    (worst < 0.02   ? good
     : worst < 0.07 ? fair
                    : poor) += (worst < 0.02   ? good
                                : worst < 0.07 ? fair
                                               : poor)
                                       .empty()
                                   ? m.name
                                   : ", " + m.name;
  }
  rep.plot("schlick_error", "Schlick minus exact, by angle", errs, "angle of incidence (deg)",
           "F_Schlick - F_exact");
  rep.table({"material", "f0", "max abs error", "at (deg)", "RMS over cos", "max relative error"},
            rows);
  rep.md() << "Largest error below 0.02: " << good << ". Between 0.02 and 0.07: " << fair
           << ". Above 0.07: " << poor
           << ". The errors peak between 74 and 85 deg; a per-material "
              "choice with an error budget (what `brdfkit glsl --max-error` is for) is worth "
              "having.\n\n";
}

// 3. The course notes' sin/tan form against the cosine form.
void course_notes_form(notebook::Report& rep) {
  double diff = 0;
  for (double eta : {1.5, 1.0 / 1.5, 1.333, 2.4})
    for (int i = -1000; i <= 1000; ++i) {
      const double c = i / 1000.0;
      diff =
          std::max(diff, std::abs(fresnel_dielectric_sin_tan(c, eta) - fresnel_dielectric(c, eta)));
    }
  rep.md() << "## The course notes' form\n\nThe notes give F = 1/2 (sin^2(phi - theta)/sin^2(phi + "
              "theta) + "
              "tan^2(phi - theta)/tan^2(phi + theta)). `fresnel_dielectric_sin_tan` implements it "
              "(with its "
              "0/0 limit at normal incidence); over eta in {1.5, 1/1.5, 1.333, 2.4} and both sides "
              "of the "
              "interface the largest difference from the cosine form is **"
           << num(diff, 3) << "**.\n\n";
}

// 4. Cost, scalar, this translation unit (the vectorised numbers come from bench_eval).
void cost(notebook::Report& rep) {
  std::vector<double> cosv(1 << 16), out(cosv.size());
  for (std::size_t i = 0; i < cosv.size(); ++i) cosv[i] = (i + 0.5) / cosv.size();
  auto timed = [&](auto&& f) {
    double sink = 0;
    const double t = notebook::best_time([&] {
      for (std::size_t i = 0; i < cosv.size(); ++i) out[i] = f(cosv[i]);
      sink += out[7];
    });
    return t / cosv.size() * 1e9 + sink * 0;
  };
  const double ts = timed([](double c) { return fresnel_schlick(c, 0.04); });
  const double td = timed([](double c) { return fresnel_dielectric(c, 1.5); });
  const double tc = timed([](double c) { return fresnel_conductor(c, 0.22, 3.2); });
  const double tt = timed([](double c) { return fresnel_dielectric_sin_tan(c, 1.5); });
  rep.md() << "## Cost\n\n";
  rep.table({"form (double, one channel, this program's loop)", "ns/eval", "ratio to Schlick"},
            {{"Schlick", num(ts, 3), "1"},
             {"exact dielectric (cosine form)", num(td, 3), num(td / ts, 3)},
             {"exact conductor (real arithmetic)", num(tc, 3), num(tc / ts, 3)},
             {"the notes' sin/tan form", num(tt, 3), num(tt / ts, 3)}});
  rep.md()
      << "Timings are from this machine and this program's loop (compiled for baseline x86-64); "
         "`build/bench/bench_eval --benchmark_filter=Fresnel` measures the same ratios with Google "
         "Benchmark, and `BM_Batch` shows them inside the full vectorised Cook-Torrance kernel.\n";
}

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Exact Fresnel against Schlick");
  rep.md()
      << "Question: how far is Schlick's approximation F = f0 + (1 - f0)(1 - cos)^5 from the exact "
         "Fresnel reflectance, at which angles, for which materials; and what does the exact form "
         "cost? Schlick uses f0 taken from the exact value at normal incidence, so both agree at 0 "
         "deg.\n\n"
         "Exact forms: `fresnel_dielectric` (the cosine or g form) and `fresnel_conductor` "
         "(complex "
         "index in real arithmetic). Metals: n, k from `data/nk/` (refractiveindex.info, CC0) at "
         "550 nm.\n\n";

  std::vector<Interface> all{{"glass (1.5)", 1.5, 0}, {"water (1.333)", 1.333, 0}};
  for (const char* m : {"Au_Johnson", "Ag_Johnson", "Cu_Johnson", "Al_Rakic", "Cr_Johnson",
                        "Fe_Johnson", "Ni_Johnson", "Ti_Johnson"}) {
    const auto t = read_nk_table(std::string(BRDFKIT_DATA_DIR) + "/nk/" + m + ".yml");
    const NkSample s = nk_at(t, 550);
    all.push_back(
        {std::string(m).substr(0, 2) + " 550 nm (" + num(s.n, 3) + " + " + num(s.k, 3) + "i)", s.n,
         s.k});
  }

  dielectric_curves(rep, all);
  errors_by_angle(rep, all);
  course_notes_form(rep);
  cost(rep);
  rep.write();
}
