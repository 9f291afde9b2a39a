// Notebook: how fast does each point set and mapping converge on the integrals the checks
// compute, and what does each cost? RMSE over 32 randomisations at N = 2^k, against references
// from deterministic quadrature; slopes fitted over N >= 256; error against time.
//
// Run: cmake --build build --target run_montecarlo_convergence
#include <chrono>
#include <cmath>
#include <numeric>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/montecarlo/integrate.hpp"
#include "brdfkit/montecarlo/quadrature.hpp"
#include "report.hpp"

using namespace brdfkit;
using namespace brdfkit::montecarlo;
using notebook::num;

struct Case {
  std::string name, json;
  double theta_deg, width;
};

/// A case's reference albedo: kd exactly for Lambert; for the lobes the h-domain quadrature's
/// error estimate (1e-5 with the V-cavity's kink) is above the errors being measured, so it is
/// an Owen-Sobol estimate with 64 x 2^20 BRDF samples, shown with its sigma.
RgbEstimate reference_albedo(const AnalyticBrdf& f, const Vec3<double>& wo) {
  if (f.material().params.model == Model::lambert) return {f.material().params.kd, Rgb<double>(0)};
  IntegratorOptions big;
  big.samples = std::size_t{1} << 20;
  big.replicates = 64;
  big.seed = 99;
  return directional_albedo(f, wo, big);
}

/// One point set and mapping on a case: the relative RMSE over `reps` randomisations at
/// N = 2^4 ... 2^14 against N and against time, the least-squares slope of log RMSE on log N
/// over N >= 256, and at N = 4096 the error, the time of one estimate and the efficiency
/// 1 / (MSE t).
struct Convergence {
  notebook::Report::Series by_n, by_t;
  double slope, at4096, time4096, efficiency;
};
Convergence convergence(const AnalyticBrdf& f, const Vec3<double>& wo, double ref, PointSet ps,
                        Mapping m, int reps) {
  notebook::Report::Series sn(to_string(ps) + " + " + to_string(m)),
      st(to_string(ps) + " + " + to_string(m));
  std::vector<double> lx, ly;
  double at4096 = 0, time4096 = 0;
  for (int k = 4; k <= 14; ++k) {
    const std::size_t n = std::size_t{1} << k;
    IntegratorOptions o;
    o.points = ps;
    o.mapping = m;
    o.samples = n;
    o.replicates = 1;
    double se = 0;
    for (int r = 0; r < reps; ++r) {
      o.seed = derive_seed(7, static_cast<std::uint64_t>(r));
      se += std::pow(directional_albedo(f, wo, o).value.x - ref, 2);
    }
    const double rel = std::sqrt(se / reps) / ref;
    if (n == 4096) {
      at4096 = rel;
      time4096 = notebook::best_time([&] { directional_albedo(f, wo, o); }, 3);
    }
    sn.rows.push_back({static_cast<double>(n), rel});
    if (n >= 256) lx.push_back(std::log(double(n))), ly.push_back(std::log(rel));
  }
  const double mx = std::accumulate(lx.begin(), lx.end(), 0.0) / lx.size();
  const double my = std::accumulate(ly.begin(), ly.end(), 0.0) / ly.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < lx.size(); ++i)
    sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
  // time axis: the time of one estimate grows linearly with N, measured at N = 4096
  for (auto& row : sn.rows) st.rows.push_back({time4096 * row[0] / 4096, row[1]});
  return {sn, st, sxy / sxx, at4096, time4096, 1 / (at4096 * at4096 * time4096)};
}

/// One case: its reference, then every point set and mapping, against N and against time.
void case_section(notebook::Report& rep, const Case& c) {
  const PointSet sets[] = {PointSet::random, PointSet::stratified, PointSet::sobol_owen};
  const Mapping maps[] = {Mapping::uniform, Mapping::cosine, Mapping::brdf};
  const int reps = 32;
  const AnalyticBrdf f(parse_material(c.json, c.name));
  const double t = c.theta_deg * M_PI / 180;
  const Vec3<double> wo(std::sin(t), 0, std::cos(t));
  // the reference (reference_albedo), next to the quadrature value
  const RgbEstimate quad = albedo_quadrature(f, wo, c.width);
  const RgbEstimate ref = reference_albedo(f, wo);
  rep.md() << "## " << c.name << " (theta_o = " << c.theta_deg << " deg)\n\n"
           << describe(f.material().params)
           << (f.material().params.model == Model::lambert
                   ? std::string()
                   : ", sampling " + to_string(f.sampling()))
           << ". Reference albedo " << num(ref.value.x, 10) << " +- " << num(ref.std_error.x, 2)
           << (f.material().params.model == Model::lambert ? " (exact: kd)"
                                                           : " (Owen-Sobol, 64 x 2^20)")
           << "; quadrature " << num(quad.value.x, 10) << " +- " << num(quad.std_error.x, 2)
           << ".\n\n";
  std::vector<notebook::Report::Series> by_n, by_t;
  std::vector<std::vector<std::string>> rows;
  double base_eff = 0;
  for (Mapping m : maps)
    for (PointSet ps : sets) {
      const Convergence cv = convergence(f, wo, ref.value.x, ps, m, reps);
      if (ps == PointSet::random && m == Mapping::uniform) base_eff = cv.efficiency;
      by_n.push_back(cv.by_n);
      by_t.push_back(cv.by_t);
      rows.push_back({to_string(ps), to_string(m), num(cv.slope, 3), num(cv.at4096, 3),
                      num(cv.time4096 * 1e3, 3), num(cv.efficiency / base_eff, 3)});
    }
  rep.plot(c.name + "_error_vs_n", c.name + ": relative RMSE against N", by_n,
           "N (samples per estimate)", "relative RMSE", "set logscale xy\nset format y '%.0e'");
  rep.plot(c.name + "_error_vs_time", c.name + ": relative RMSE against time (this machine)", by_t,
           "seconds per estimate", "relative RMSE",
           "set logscale xy\nset format y '%.0e'\nset format x '%.0e'");
  rep.table({"points", "mapping", "slope (N >= 256)", "rel. RMSE at 4096",
             "ms per estimate at 4096", "efficiency 1/(MSE t) vs random+uniform"},
            rows);
}

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Monte Carlo convergence by point set and mapping");
  rep.md()
      << "Question: on the directional-albedo integrals that `brdfkit check` estimates, how does "
         "the relative RMS error fall with the number of samples N for each point set (independent "
         "random, jittered, Owen-scrambled Sobol) and each mapping (uniform hemisphere, cosine, "
         "the "
         "BRDF's own importance sampling), and which wins per unit of time?\n\n"
         "Method: 32 independent randomisations per N = 2^k; relative RMSE against a reference "
         "(stated per case); slope = least squares of log RMSE "
         "on log N over N >= 256. Time = best of 3 runs of one estimate at N = 4096 on this "
         "machine.\n\n";
  const std::vector<Case> cases{
      {"lambert", R"({"model":"lambert","kd":0.8})", 45, 1.0},
      {"ct_vcavity_schlick_a0.5",
       R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.5,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04}})",
       45, 0.5},
      {"ct_vcavity_schlick_a0.1",
       R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04}})",
       45, 0.1},
      {"ct_smith_a0.3",
       R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"none"}})",
       60, 0.3},
  };
  core::ProgressLine progress_cases("montecarlo_convergence", std::size(cases), true);
  for (const Case& c : cases) {
    progress_cases.step(c.name);
    case_section(rep, c);
  }
  progress_cases.clear();
  rep.md()
      << "Reading the tables: with the cosine or BRDF mapping Lambert's estimator has zero "
         "variance "
         "(the weight is kd for every sample), so those rows only show rounding. Owen-scrambled "
         "Sobol reaches slopes near -1.5 only on smooth integrands (Lambert, uniform mapping); "
         "importance sampling makes the integrand discontinuous where reflected directions "
         "cross the horizon, which caps QMC near N^-0.75 (performance.md §1.2) while still cutting "
         "the "
         "constant by orders of magnitude for narrow lobes. The check suite uses Owen-Sobol with "
         "BRDF "
         "sampling and 16 replicates for its error bars.\n";
  rep.write();
}
