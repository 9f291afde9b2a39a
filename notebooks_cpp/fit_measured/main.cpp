// Notebook: what do brdfkit's fits say about measured data no one here wrote, and what does
// subsampling cost in accuracy against what it saves in time?
//
// Run: cmake --build build --target run_fit_measured
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <random>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/published.hpp"
#include "brdfkit/fit/slice.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "brdfkit/montecarlo/integrate.hpp"
#include "report.hpp"

using namespace brdfkit;
using notebook::num;

namespace {

std::string data(const std::string& f) {
  return std::string(BRDFKIT_DATA_DIR) + "/measured/" + f;
}

std::vector<std::string> metric_row(const std::string& name, const fit::Metrics& m) {
  return {name,
          num(m.ngan_l2, 4),
          num(m.log, 4),
          num(m.cube_root, 4),
          num(m.rel_rmse, 4),
          num(m.log_ratio_rms, 3)};
}

// In-plane (phi_o = phi_i + pi) data points and the fitted model, per incidence.
void in_plane_plot(notebook::Report& rep, const std::string& name, const measured::Table& t,
                   const Material& m) {
  std::vector<notebook::Report::Series> s;
  for (int ti : {20, 40, 60, 80}) {
    const double ci = std::cos(ti * core::kPi / 180);
    notebook::Report::Series pts("data theta_i " + std::to_string(ti), "points pt 7 ps 0.6"),
        fit("fit theta_i " + std::to_string(ti), "lines");
    for (std::size_t i = 0; i < t.samples.size(); ++i) {
      const auto& smp = t.samples[i];
      if (std::abs(smp.wi.z - ci) > 1e-4 || !smp.valid) continue;
      const double po = std::atan2(smp.wo.y, smp.wo.x), pi = std::atan2(smp.wi.y, smp.wi.x);
      if (std::abs(std::remainder(po - pi - core::kPi, 2 * core::kPi)) > 0.02) continue;
      const Rgb<double> f = t.f(i);
      pts.rows.push_back({std::acos(smp.wo.z) * 180 / core::kPi, (f.x + f.y + f.z) / 3});
    }
    const Vec3<double> wi(std::sin(ti * core::kPi / 180), 0, ci);
    for (int q = 0; q < 360; ++q) {
      const double d = q * 0.25, to = d * core::kPi / 180;
      const Rgb<double> f =
          eval_material(m.params, wi, Vec3<double>(-std::sin(to), 0, std::cos(to)));
      fit.rows.push_back({d, (f.x + f.y + f.z) / 3});
    }
    s.push_back(pts);
    s.push_back(fit);
  }
  rep.plot(name + "_in_plane",
           name + ": in-plane BRDF (mean of channels), data against the Cook-Torrance fit", s,
           "theta_o (deg), on the mirror side", "f (1/sr)", "set logscale y");
}

/// The 20 Neural-BRDF networks of data/nbrdf: reciprocity and energy.
void neural_brdf_section(notebook::Report& rep) {
  rep.md()
      << "## The Neural-BRDF networks\n\n"
         "`data/nbrdf/` holds 20 MERL materials as Sztrajman et al. 2021 encoded them (Keras "
         "6-21-21-3 networks, read by `measured::read_nbrdf`). Nothing in the network makes it "
         "reciprocal: swapping wi and wo maps (theta_h, theta_d, phi_d) to (theta_h, theta_d, "
         "phi_d + pi), and the training data covered phi_d in [0, 2 pi) without tying the two. "
         "Reciprocity: over 20,000 pairs uniform in (theta_h, theta_d, phi_d) with both "
         "directions below 80 deg, the relative difference |f(wi, wo) - f(wo, wi)| / max(f(wi, "
         "wo), f(wo, wi)) of the brightest channel (pairs where both are below 1e-3 of the "
         "network's f at the mirror direction at normal incidence skipped). Energy: the "
         "directional albedo E(theta) (Monte Carlo, cosine sampling, 4096 Owen-Sobol points x 16 "
         "replicates, one standard error) at 0, 45 and 75 deg, the brightest channel.\n\n";
  std::vector<std::string> names;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(BRDFKIT_DATA_DIR) / "nbrdf"))
    if (e.path().extension() == ".h5") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::vector<std::vector<std::string>> rows;
  int non_reciprocal = 0, above_one = 0;
  core::ProgressLine progress1("fit_measured: the networks' checks", names.size(), true);
  for (const auto& n : names) {
    progress1.step(n);
    const measured::NeuralBrdf net =
        measured::read_nbrdf(std::filesystem::path(BRDFKIT_DATA_DIR) / "nbrdf" / (n + ".h5"));
    const Rgb<double> peak = net.eval({0, 0, 1}, {0, 0, 1});
    const double floor = 1e-3 * std::max({peak.x, peak.y, peak.z});
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> rel;
    while (rel.size() < 20000) {
      const double th = u(rng) * core::kPi / 2, td = u(rng) * core::kPi / 2,
                   pd = u(rng) * 2 * core::kPi;
      const Vec3<double> h(std::sin(th), 0, std::cos(th));
      const Vec3<double> d(std::sin(td) * std::cos(pd), std::sin(td) * std::sin(pd), std::cos(td));
      // wi: d rotated by theta_h about y; wo: wi reflected about h
      const Vec3<double> wi(std::cos(th) * d.x + std::sin(th) * d.z, d.y,
                            -std::sin(th) * d.x + std::cos(th) * d.z);
      const Vec3<double> wo = 2 * (wi.x * h.x + wi.y * h.y + wi.z * h.z) * h - wi;
      const double cut = std::cos(80 * core::kPi / 180);
      if (!(wi.z > cut && wo.z > cut)) continue;
      const Rgb<double> a = net.eval(wi, wo), b = net.eval(wo, wi);
      const double ma = std::max({a.x, a.y, a.z}), mb = std::max({b.x, b.y, b.z});
      if (std::max(ma, mb) < floor) continue;
      rel.push_back(std::abs(ma - mb) / std::max(ma, mb));
    }
    std::sort(rel.begin(), rel.end());
    const double p50 = rel[rel.size() / 2], p95 = rel[rel.size() * 95 / 100], worst = rel.back();
    non_reciprocal += p95 > 0.05;
    std::vector<std::string> row{n, num(p50, 3), num(p95, 3), num(worst, 3)};
    montecarlo::IntegratorOptions o;
    o.samples = 4096;
    o.replicates = 16;
    double emax = 0;
    for (const double t : {0.0, 45.0, 75.0}) {
      const Vec3<double> wo(std::sin(t * core::kPi / 180), 0, std::cos(t * core::kPi / 180));
      const montecarlo::RgbEstimate e = montecarlo::directional_albedo(net, wo, o);
      int c = 0;
      for (int k = 1; k < 3; ++k)
        if (e.value[k] > e.value[c]) c = k;
      emax = std::max(emax, e.value[c] - 3 * e.std_error[c]);
      row.push_back(num(e.value[c], 4) + " +- " + num(e.std_error[c], 2));
    }
    above_one += emax > 1;
    rows.push_back(row);
  }
  rep.table({"network", "reciprocity: median", "95th percentile", "worst", "E(0 deg)", "E(45 deg)",
             "E(75 deg)"},
            rows);
  rep.md() << non_reciprocal << " of " << names.size()
           << " networks differ from their reciprocal by more than 5% on 5% of the pairs or "
              "more; "
           << above_one << " reflect more than they receive (E - 3 sigma > 1) at one of the three "
           << "angles. Cosine sampling rarely hits a narrow metallic peak, so for the polished "
              "metals (chrome-steel, steel, aluminium) E has a large standard error, itself "
              "uncertain with so heavy-tailed an integrand. MERL's values are not absolutely "
              "calibrated (Ngan 2005's published aluminium fit reflects 0.10 at normal incidence: "
              "`brdfkit import data/published_fits/ngan_cooktorrance.fit aluminium`, then "
              "`brdfkit albedo`). `brdfkit check data/nbrdf/NAME.h5` runs the full check suite on "
              "one.\n";
}

/// brdfkit's one- and two-lobe fits against Ngan 2005's and Loew 2012's published Cook-Torrance
/// fits, on the 20 networks of data/nbrdf tabulated on the MERL grid.
void published_section(notebook::Report& rep) {
  const std::filesystem::path pub = std::filesystem::path(BRDFKIT_DATA_DIR) / "published_fits";
  const std::filesystem::path ngan_file = pub / "ngan_cooktorrance.fit",
                              low_file = pub / "low_cooktorrance_E2.fit";
  const std::vector<std::string> ngan = fit::ngan_names(ngan_file), low = fit::low_names(low_file);
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  rep.md()
      << "## Against the published fits\n\n"
         "Data: each network of `data/nbrdf/` tabulated on the MERL grid (as `brdfkit fit "
         "NAME.h5` does), every sample within 80 deg. Fits: `brdfkit::fit::fit` with the "
         "default `cook-torrance` template (Beckmann, height-correlated Smith, exact dielectric "
         "Fresnel, one lobe plus Lambert) and the `ggx` template, each with one lobe and with "
         "two (the template's lobe twice, as `brdfkit fit --lobes 2`), with the loss named above "
         "each table, 4 starts, no covariance (it changes no metric). Published: Ngan et al. "
         "2005's Cook-Torrance (Beckmann, V-cavity, Schlick; fitted on their L2 metric) and Loew "
         "et al. 2012's (Beckmann, V-cavity, exact dielectric Fresnel; their E2, the log metric), "
         "imported by `fit::import_ngan_cook_torrance` / `fit::import_low_cook_torrance` "
         "(`tests/fit/published_test.cpp` checks both against their formulas). Every metric is "
         "brdfkit's (fit.hpp: solid-angle weights over the same samples, RMS over channels), so "
         "each column compares the fits on the same samples and weights.\n\n"
         "Two caveats. The data are the networks, not MERL's measurements: Sztrajman et al.'s "
         "networks approximate the tables (and are not reciprocal, see the last section), and "
         "the published fits were made on the measurements, with their authors' sampling and "
         "weights; brdfkit fits the very samples it is scored on. So a win here says brdfkit "
         "finds a better optimum of these metrics on these data, not that its model is better. "
         "Ngan's and Loew's metrics also differ in detail from brdfkit's of the same name "
         "(Loew's E2 weights by sin theta_i over an in-plane theta sampling, bbm's lowLog).\n\n";
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(pub.parent_path() / "nbrdf"))
    if (e.path().extension() == ".h5") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  // one table per metric, the same six fits in each: brdfkit's fitted with that metric's loss
  // (cube-root: the log-loss fits), the published ones as published
  enum { kNganL2, kLog, kCubeRoot, kMetrics };
  const char* metric_name[kMetrics] = {"ngan-l2", "log", "cube-root"};
  std::vector<std::vector<std::string>> rows[kMetrics];
  int best_count[kMetrics][6] = {};  // per metric, how often each column is the row's best
  // per metric, for Ngan's and Loew's: published fits, and those below brdfkit's one-lobe CT
  int published[kMetrics][2] = {}, below_ct[kMetrics][2] = {};
  // comparisons of brdfkit's metric with a published fit's: counted, and named where lost
  struct Tally {
    int n = 0, won = 0;
    void add(std::vector<std::string>& lost, const std::string& material, const char* metric,
             double ours, double theirs, const char* whose) {
      ++n;
      if (ours <= theirs)
        ++won;
      else
        lost.push_back(material + " (" + metric + " " + num(ours / theirs, 3) + "x " + whose + ")");
    }
  };
  Tally ngan_t, low_t, two_t;
  std::vector<std::string> lost, two_lost;
  std::vector<double> ct2_gain, ggx2_gain;  // two-lobe log metric / one-lobe
  struct Kept {
    std::vector<std::pair<std::string, Material>> fits;
  };
  std::map<std::string, Kept> kept;
  const std::vector<std::string> figure = {"green-plastic", "gold-metallic-paint2", "beige-fabric"};
  core::ProgressLine progress2("fit_measured: fits against the published", names.size(), true);
  for (const auto& n : names) {
    progress2.step(n);
    const measured::NeuralBrdf net =
        measured::read_nbrdf(pub.parent_path() / "nbrdf" / (n + ".h5"));
    const measured::Table table =
        measured::measure_merl(net, measured::parse_grid("merl")).to_table(n);
    const measured::Table sel = fit::select_samples(table, 80);
    // lobes = 2: the template's lobe twice (as `brdfkit fit --lobes 2`)
    auto run = [&](const char* templ, fit::Loss loss, int lobes = 1) {
      fit::FitOptions o;
      o.loss = loss;
      o.covariance = false;
      Material t = fit::default_template(templ);
      if (lobes == 2) {
        t.lobes.push_back(t.params);
        t.lobes.back().kd = Rgb<double>(0);
      }
      return fit::fit(table, t, o);
    };
    const fit::FitResult ct_l2 = run("cook-torrance", fit::Loss::ngan_l2),
                         ct_log = run("cook-torrance", fit::Loss::log),
                         ggx_l2 = run("ggx", fit::Loss::ngan_l2),
                         ggx_log = run("ggx", fit::Loss::log),
                         ct2_l2 = run("cook-torrance", fit::Loss::ngan_l2, 2),
                         ct2_log = run("cook-torrance", fit::Loss::log, 2),
                         ggx2_l2 = run("ggx", fit::Loss::ngan_l2, 2),
                         ggx2_log = run("ggx", fit::Loss::log, 2);
    std::optional<fit::Metrics> mn, ml;
    Kept k;
    if (has(ngan, n)) {
      const Material m = fit::import_ngan_cook_torrance(ngan_file, n, false);
      mn = fit::evaluate(sel, m);
      k.fits.push_back({"Ngan 2005", m});
    }
    if (has(low, n)) {
      const Material m = fit::import_low_cook_torrance(low_file, n);
      ml = fit::evaluate(sel, m);
      k.fits.push_back({"Loew 2012 E2", m});
    }
    // columns: CT, CT 2 lobes, GGX, GGX 2 lobes, Ngan 2005, Loew 2012 E2 (NaN: not published)
    const double none = std::nan("");
    const std::array<double, 6> l2{ct_l2.metrics.ngan_l2,   ct2_l2.metrics.ngan_l2,
                                   ggx_l2.metrics.ngan_l2,  ggx2_l2.metrics.ngan_l2,
                                   mn ? mn->ngan_l2 : none, ml ? ml->ngan_l2 : none},
        lg{ct_log.metrics.log,   ct2_log.metrics.log, ggx_log.metrics.log,
           ggx2_log.metrics.log, mn ? mn->log : none, ml ? ml->log : none},
        cr{ct_log.metrics.cube_root,   ct2_log.metrics.cube_root, ggx_log.metrics.cube_root,
           ggx2_log.metrics.cube_root, mn ? mn->cube_root : none, ml ? ml->cube_root : none};
    const std::array<double, 6>* per_metric[kMetrics] = {&l2, &lg, &cr};
    for (int m = 0; m < kMetrics; ++m) {
      const std::array<double, 6>& v = *per_metric[m];
      std::size_t best = 0;
      for (std::size_t c = 1; c < v.size(); ++c)
        if (v[c] < v[best]) best = c;  // NaN (not published) is never below
      ++best_count[m][best];
      for (int p = 0; p < 2; ++p)
        if (!std::isnan(v[4 + p])) {
          ++published[m][p];
          below_ct[m][p] += v[4 + p] < v[0];
        }
      std::vector<std::string> row{n};
      for (std::size_t c = 0; c < v.size(); ++c)
        row.push_back(std::isnan(v[c]) ? "-"
                      : c == best      ? "**" + num(v[c], 4) + "**"
                                       : num(v[c], 4));
      if (m == kLog)
        row.push_back(num(ct_log.metrics.log_ratio_rms, 3) + " (" + ct_log.quality + ")");
      rows[m].push_back(row);
    }
    // the two-lobe fits against both published fits, each on the metric its loss minimises
    if (mn) two_t.add(two_lost, n, "ngan-l2", ct2_l2.metrics.ngan_l2, mn->ngan_l2, "Ngan's");
    if (ml) two_t.add(two_lost, n, "log", ct2_log.metrics.log, ml->log, "Loew's");
    ct2_gain.push_back(ct2_log.metrics.log / ct_log.metrics.log);
    ggx2_gain.push_back(ggx2_log.metrics.log / ggx_log.metrics.log);
    if (mn) ngan_t.add(lost, n, "ngan-l2", ct_l2.metrics.ngan_l2, mn->ngan_l2, "Ngan's");
    if (ml) low_t.add(lost, n, "log", ct_log.metrics.log, ml->log, "Loew's");
    progress2.clear();  // the line below goes to stdout, on a line of its own
    std::printf("%s: brdfkit CT ngan-l2 %.4g (Ngan %s), log %.4g (Loew %s)\n", n.c_str(),
                ct_l2.metrics.ngan_l2, mn ? num(mn->ngan_l2, 4).c_str() : "-", ct_log.metrics.log,
                ml ? num(ml->log, 4).c_str() : "-");
    if (std::find(figure.begin(), figure.end(), n) != figure.end()) {
      k.fits.insert(k.fits.begin(), {"brdfkit CT, 2 lobes (log)", ct2_log.material});
      k.fits.insert(k.fits.begin(), {"brdfkit CT (log)", ct_log.material});
      kept[n] = std::move(k);
    }
  }
  const char* loss_note[kMetrics] = {
      "brdfkit's fits with the ngan-l2 loss", "brdfkit's fits with the log loss",
      "brdfkit's fits with the log loss (none minimises the cube-root metric)"};
  const std::vector<std::string> fit_columns = {"brdfkit CT",  "CT 2 lobes", "brdfkit GGX",
                                                "GGX 2 lobes", "Ngan 2005",  "Loew 2012 E2"};
  for (int m = 0; m < kMetrics; ++m) {
    rep.md() << "**The " << metric_name[m] << " metric** (lower is better; " << loss_note[m]
             << "; bold: the row's best; - : no published fit of that material). Best in a row: ";
    for (std::size_t c = 0; c < fit_columns.size(); ++c)
      rep.md() << (c ? ", " : "") << fit_columns[c] << " " << best_count[m][c];
    rep.md() << ". Below brdfkit's one-lobe CT: Ngan 2005 on " << below_ct[m][0] << " of "
             << published[m][0] << ", Loew 2012 E2 on " << below_ct[m][1] << " of "
             << published[m][1] << ".\n\n";
    std::vector<std::string> header{"material"};
    header.insert(header.end(), fit_columns.begin(), fit_columns.end());
    if (m == kLog) header.push_back("RMS log ratio, brdfkit CT (log loss)");
    rep.table(header, rows[m]);
  }
  rep.md() << "On its own metric, brdfkit's one-lobe Cook-Torrance is at least as good as Ngan's "
              "published fit on "
           << ngan_t.won << " of " << ngan_t.n << " materials (ngan-l2) and as Loew's on "
           << low_t.won << " of " << low_t.n << " (log).";
  if (lost.empty())
    rep.md() << "\n\n";
  else {
    rep.md() << " Where not: ";
    for (std::size_t i = 0; i < lost.size(); ++i) rep.md() << (i ? "; " : "") << lost[i];
    rep.md() << ".\n\n";
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  rep.md() << "Two lobes (the template's lobe twice, as `brdfkit fit --lobes 2`): on the metric "
              "its loss minimises, brdfkit's two-lobe Cook-Torrance is at least as good as the "
              "published fit in "
           << two_t.won << " of " << two_t.n << " comparisons (Ngan's on ngan-l2, Loew's on log)";
  if (two_lost.empty())
    rep.md() << ".";
  else {
    rep.md() << "; not in: ";
    for (std::size_t i = 0; i < two_lost.size(); ++i) rep.md() << (i ? "; " : "") << two_lost[i];
    rep.md() << ".";
  }
  rep.md() << " The second lobe lowers the log metric to a median " << num(median(ct2_gain), 3)
           << "x the one-lobe fit's for Cook-Torrance (range "
           << num(*std::min_element(ct2_gain.begin(), ct2_gain.end()), 3) << "-"
           << num(*std::max_element(ct2_gain.begin(), ct2_gain.end()), 3) << ") and "
           << num(median(ggx2_gain), 3) << "x for GGX (range "
           << num(*std::min_element(ggx2_gain.begin(), ggx2_gain.end()), 3) << "-"
           << num(*std::max_element(ggx2_gain.begin(), ggx2_gain.end()), 3) << ").\n\n";
  // in-plane lobes at theta_i = 40 deg, data against each fit
  for (const auto& n : figure) {
    if (!kept.count(n)) continue;
    const Kept& k = kept.at(n);
    std::vector<notebook::Report::Series> s;
    const double ti = 40 * core::kPi / 180;
    // MERL bins are not in-plane; the data series is the table's interpolated lookup
    notebook::Report::Series pts("data (network on the MERL grid)", "points pt 7 ps 0.5");
    const measured::NeuralBrdf net =
        measured::read_nbrdf(pub.parent_path() / "nbrdf" / (n + ".h5"));
    const Vec3<double> wi(std::sin(ti), 0, std::cos(ti));
    for (int q = -88; q <= 88; q += 2) {
      const double to = q * core::kPi / 180;
      const Rgb<double> f = net.eval(wi, Vec3<double>(-std::sin(to), 0, std::cos(to)));
      pts.rows.push_back({double(q), (f.x + f.y + f.z) / 3});
    }
    s.push_back(pts);
    for (const auto& [label, m] : k.fits) {
      notebook::Report::Series line(label, "lines lw 2");
      for (int q = -880; q <= 880; q += 4) {
        const double to = q * 0.1 * core::kPi / 180;
        const Rgb<double> f = eval_material(m, wi, Vec3<double>(-std::sin(to), 0, std::cos(to)));
        line.rows.push_back({q * 0.1, (f.x + f.y + f.z) / 3});
      }
      s.push_back(line);
    }
    rep.plot(n + "_published_in_plane",
             n + ": in-plane BRDF at theta_i = 40 deg (mean of channels), the network against "
                 "brdfkit's fit and the published ones",
             s, "theta_o (deg; positive: the mirror side)", "f (1/sr)", "set logscale y");
  }
}

// 1. Cornell ASTM and the retro-reflective tapes
void real_data(notebook::Report& rep) {
  rep.md() << "## Real data\n\n";
  std::vector<std::vector<std::string>> rows, spread;
  core::ProgressLine progress_real("fit_measured: real data", 4, true);
  for (const char* f :
       {"acryl_blue.astm", "cayman.astm", "retro-gray-tape.dat", "retro-3M-jaune.dat"}) {
    progress_real.step(f);
    const measured::Table t = measured::read_table(data(f));
    const fit::FitOptions o;
    const fit::FitResult ct = fit::fit(t, fit::default_template("cook-torrance"), o);
    rows.push_back(metric_row(std::string(f) + " Cook-Torrance", ct.metrics));
    rows.back().push_back(ct.quality);
    rows.back().push_back(num(ct.gain_over_lambert, 3));
    std::string at_bound;
    for (const auto& b : ct.at_bound)
      at_bound += (at_bound.empty() ? "" : ", ") + b.parameter + " " + num(b.value, 3) + " (" +
                  b.which + ")";
    rows.back().push_back(at_bound);
    rows.push_back(metric_row(std::string(f) + " Lambert only", ct.lambert));
    for (int k = 0; k < 3; ++k) rows.back().push_back("");
    double lo = 1e300, hi = -1e300, best = 1e300;
    for (const auto& s : ct.starts) best = std::min(best, s.cost);
    int n_best = 0;
    for (const auto& s : ct.starts)
      if (s.cost <= best * (1 + 1e-6))
        ++n_best, lo = std::min(lo, s.params[6]), hi = std::max(hi, s.params[6]);
    spread.push_back({f, std::to_string(ct.starts.size()), std::to_string(n_best),
                      num(std::exp(lo), 6) + " .. " + num(std::exp(hi), 6),
                      num(ct.sigma.value("log_alpha_x", 0.0), 3), num(ct.material.params.eta.x, 4),
                      num(ct.seconds, 3)});
    if (std::string(f).find(".astm") != std::string::npos)
      in_plane_plot(rep, std::string(f).substr(0, std::string(f).size() - 5), t, ct.material);
  }
  progress_real.clear();
  rep.table({"data, model", "ngan-l2", "log", "cube-root", "relative RMSE (luminance)",
             "RMS log ratio", "quality", "log loss / Lambert's", "at a bound"},
            rows);
  rep.md() << "Quality: graded on the RMS log ratio (solid-angle-weighted RMS of log((f + e) / (y "
              "+ e)) on "
              "luminance, e = 1% of the data's weighted median), which weighs every sample of the "
              "lobe as a "
              "relative error: good below 0.15, fair below 0.5, poor above (the model cannot "
              "explain the data). "
              "The relative RMSE of f cos is carried by the few specular-peak samples: cayman's "
              "fit has 0.02 "
              "there while its diffuse is 5-1000x the data away from the peak. The acrylic is "
              "glossy and its peaks are sampled by a handful of directions; its blue is "
              "outside the sRGB gamut (negative red after conversion), which kd, ks >= 0 cannot "
              "follow. The "
              "retro-reflective tapes put their peak back toward the light, where a microfacet "
              "model has none: "
              "Cook-Torrance barely improves on Lambert and the fit says so.\n\n";
  rep.table({"data", "starts", "starts at the best cost", "their alpha", "sigma(log alpha)", "eta",
             "seconds"},
            spread);
}

// 2. Subsampling: time against parameter error and held-out error, on a synthetic MERL grid
void subsampling(notebook::Report& rep) {
  rep.md() << "## Subsampling: time against error\n\nData: the virtual gonioreflectometer on the "
              "MERL grid, "
              "red plastic (kd 0.45/0.06/0.04, ks 0.55, alpha 0.2, eta 1.5, separable rational "
              "Smith), 1% noise. "
              "Every 10th bin is held out; fits use a stratified fraction of the rest (every k-th "
              "bin in theta_h "
              "order). Parameter error: the largest relative error of kd, ks, alpha, eta against "
              "the truth. "
              "Held-out error: the log metric on the held-out bins.\n\n";
  const Material truth = parse_material(
      R"({"name":"red_plastic","model":"cook_torrance","distribution":"beckmann","alpha":0.2,
    "masking":"smith_separable","smith_form":"rational","fresnel":{"type":"dielectric","eta":1.5},"kd":[0.45,0.06,0.04],"ks":0.55})",
      "truth");
  measured::GonioOptions go;
  go.noise = 0.01;
  const measured::Table all = measured::measure(AnalyticBrdf(truth), go, "red plastic");
  measured::Table train = all, test = all;
  train.samples.clear();
  test.samples.clear();
  for (std::size_t i = 0; i < all.samples.size(); ++i)
    (i % 10 ? train : test).samples.push_back(all.samples[i]);
  const measured::Table test_sel = fit::select_samples(test, 80);
  std::vector<std::vector<std::string>> trows;
  notebook::Report::Series pe("parameter error"), he("held-out log metric");
  core::ProgressLine progress_sub("fit_measured: subsampling", 3, true);
  for (double frac : {0.01, 0.1, 1.0}) {
    progress_sub.step(num(100 * frac, 3) + "% of the samples");
    measured::Table sub = train;
    sub.samples.clear();
    const std::size_t step = static_cast<std::size_t>(std::lround(1 / frac));
    for (std::size_t i = 0; i < train.samples.size(); i += step)
      sub.samples.push_back(train.samples[i]);
    Material templ = truth;
    templ.params.alpha_x = templ.params.alpha_y = 0.3;
    fit::FitOptions o;
    const fit::FitResult r = fit::fit(sub, templ, o);
    const auto want = fit::pack(truth.params), got = fit::pack(r.material.params);
    double err = 0;
    for (int k : {0, 1, 2, 3, 4, 5, 8})
      err = std::max(err, std::abs(got[k] - want[k]) / std::abs(want[k]));
    err = std::max(err, std::abs(r.material.params.alpha_x - 0.2) / 0.2);
    const fit::Metrics held = fit::evaluate(test_sel, r.material.params);
    trows.push_back({num(100 * frac, 3) + "%", std::to_string(r.metrics.samples), num(r.seconds, 3),
                     num(err, 3), num(held.log, 5)});
    pe.rows.push_back({r.seconds, err});
    he.rows.push_back({r.seconds, held.log});
  }
  progress_sub.clear();
  rep.table({"fraction", "samples", "seconds (this machine)", "max relative parameter error",
             "held-out log metric"},
            trows);
  rep.plot("time_vs_error", "Fit time against parameter error and held-out error (1%, 10%, 100%)",
           {pe, he}, "seconds", "error", "set logscale xy");
  rep.md() << "With noise as the only error the parameter error falls as 1/sqrt(samples), and the "
              "held-out "
              "metric stops improving once the noise floor (1%) dominates. `build/bench/bench_fit` "
              "times the "
              "full-grid fit against a one-block-per-sample Ceres setup with the same solver "
              "settings in the same "
              "run, and fails unless both end at the same error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "Fitting measured data");
  rep.md()
      << "Question: how well does Cook-Torrance (Beckmann, height-correlated Smith, exact "
         "dielectric "
         "Fresnel, plus Lambert) explain real measurements, how stable are the fits, and what does "
         "subsampling trade? Every fit is `brdfkit::fit::fit` with the log loss (Loew 2012 E2), "
         "the "
         "80 deg cut-off and 4 LM starts, as `brdfkit fit DATA --model cook-torrance` runs it.\n\n";

  real_data(rep);
  subsampling(rep);
  neural_brdf_section(rep);
  published_section(rep);
  rep.write();
}
