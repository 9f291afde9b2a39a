#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <iostream>
#include <optional>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/fit/block.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/published.hpp"
#include "brdfkit/fit/sha256.hpp"
#include "brdfkit/fit/slice.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/merl.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "brdfkit/tools/plot.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {
namespace {

// data | model | relative error, side by side; EXR linear (alpha = data present), PNG display.
void write_slice(const fit::Slice& s, const std::filesystem::path& prefix) {
  // data for tools, linear: data | fit | relative error, alpha = data present. Its picture is
  // PREFIX_slices.png, with axes and colour bars (issue 33, item 9: the axis-less PNG of these
  // values, 810 x 270, is no longer written)
  const int w = s.width, h = s.height, W = 3 * w;
  std::vector<float> exr(static_cast<std::size_t>(W * h * 4), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      const Rgb<double> d = s.data[i], m = s.model[i];
      double err = 0;
      for (int c = 0; c < 3; ++c) err += std::abs(m[c] - d[c]) / std::max(std::abs(d[c]), 1e-4) / 3;
      const float panel[3][4] = {{float(d.x), float(d.y), float(d.z), s.valid[i] ? 1.f : 0.f},
                                 {float(m.x), float(m.y), float(m.z), 1.f},
                                 {float(err), float(err), float(err), s.valid[i] ? 1.f : 0.f}};
      // theta_d = 0 at the bottom, as in BRDF Explorer
      for (int p = 0; p < 3; ++p) {
        float* px = &exr[static_cast<std::size_t>(((h - 1 - y) * W + p * w + x) * 4)];
        for (int c = 0; c < 4; ++c) px[c] = panel[p][c];
      }
    }
  tools::write_exr(prefix.string() + ".exr", W, h, {"R", "G", "B", "A"}, exr);
}

// Figures a user reads, through gnuplot (tools/plot.hpp): for a dense table (MERL, a network)
// the theta_h x theta_d slice at phi_d = 90 deg of the data, the fit and log10(fit / data),
// with axes and colour bars (PREFIX_slices.png); for every table, the data against the fit
// sample by sample (f cos theta_i on luminance, log-log, at most 20,000 of the fitted samples,
// PREFIX_scatter.png), which works for sparse data (ASTM, CSV, ALTA) where a slice is empty.
// Both show six decades below the brightest value (a conductor's 1e-30 floor would flatten the
// rest); points below fall off the scatter's axes.
/// The luminance of a colour (Rec. 709).
double luminance(const Rgb<double>& c) {
  return c.x * 0.2126 + c.y * 0.7152 + c.z * 0.0722;
}

/// The dense table's theta_h x theta_d slice at phi_d = 90 deg: the data, the fit and their log
/// ratio, with axes and colour bars, six decades below the brightest value.
tools::Figure slice_figure(const fit::Slice& slice, const std::string& name,
                           const std::filesystem::path& prefix) {
  tools::PlotSeries d{"", "image", "1:2:3", {}}, f = d, r = d;
  double peak = -300;  // log10 of the brightest data or fit value: 6 decades below it shown
  for (std::size_t i = 0; i < slice.data.size(); ++i) {
    if (slice.valid[i] && luminance(slice.data[i]) > 0)
      peak = std::max(peak, std::log10(luminance(slice.data[i])));
    if (luminance(slice.model[i]) > 0) peak = std::max(peak, std::log10(luminance(slice.model[i])));
  }
  for (int y = 0; y < slice.height; ++y)
    for (int x = 0; x < slice.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * slice.width + x);
      // x: MERL's sqrt spacing of theta_h, u = 90 sqrt(theta_h / 90 deg); y: theta_d (deg)
      const double u = (x + 0.5) / slice.width * 90, td = (y + 0.5) / slice.height * 90;
      const double dv = luminance(slice.data[i]), fv = luminance(slice.model[i]);
      const double nan = std::nan("");
      const bool ok = slice.valid[i] && dv > 0;
      d.rows.push_back({u, td, ok ? std::log10(dv) : nan});
      f.rows.push_back({u, td, fv > 0 ? std::log10(fv) : nan});
      r.rows.push_back({u, td, ok && fv > 0 ? std::log10(fv / dv) : nan});
    }
  const std::string axes =
      "set xrange [0:90]\nset yrange [0:90]\nset size ratio -1\n"
      "set xtics ('0' 0, '1' 9.487, '5' 21.21, '10' 30, '20' 42.43, '45' 63.64, '90' 90)\n"
      "set grid front\n";
  const std::string grey =
      axes + "set palette rgb 34,35,36\nset cblabel 'log10 f (1/sr)' offset 2,0\n" +
      "set cbrange [" + std::to_string(peak - 6) + ":" + std::to_string(peak) + "]\n";
  const std::string xl = "theta_h (deg, sqrt spacing)", yl = "theta_d (deg)";
  return {{{name + ": data, phi_d = 90 deg", xl, yl, grey, {d}, false},
           {"fit", xl, yl, grey, {f}, false},
           {"log10(fit / data): red, fit too bright",
            xl,
            yl,
            axes + "set palette defined (-1 'blue', 0 'white', 1 'red')\nset cbrange [-1:1]\n"
                   "set cblabel 'log10 (fit / data)' offset 0.5,0\n",
            {r},
            false}},
          prefix.string() + "_slices.png",
          1500,
          520};
}

/// The fitted samples' data against the fit (f cos theta_i on luminance, log-log, at most 20,000
/// of them); none where no sample is positive in both.
std::vector<tools::Figure> scatter_figure(const measured::Table& table, double cutoff_deg,
                                          const Material& m, const std::string& name,
                                          const std::filesystem::path& prefix) {
  std::vector<tools::Figure> figures;
  // filled squares: at 0.3 the same 2-pixel marks as filled circles (pt 7), which took gnuplot's
  // cairo terminal 0.32 s for these 20,000 points against 0.13 s
  tools::PlotSeries pts{"samples", "points pt 5 ps 0.3", "1:2", {}},
      id{"fit = data", "lines lw 2", "1:2", {}};
  const double cut = std::cos(cutoff_deg * core::kPi / 180);
  std::size_t n = 0;  // the fitted samples: valid, within the cut-off
  for (const auto& s : table.samples) n += s.valid && s.wi.z >= cut && s.wo.z >= cut;
  const std::size_t step = std::max<std::size_t>(1, n / 20000);
  double hi = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < table.samples.size(); ++i) {
    const auto& s = table.samples[i];
    if (!(s.valid && s.wi.z >= cut && s.wo.z >= cut) || k++ % step != 0) continue;
    const double y = luminance(table.f(i)) * s.wi.z,
                 fv = luminance(eval_material(m, s.wi, s.wo)) * s.wi.z;
    if (!(y > 0) || !(fv > 0)) continue;
    pts.rows.push_back({y, fv});
    hi = std::max({hi, y, fv});
  }
  if (!pts.rows.empty()) {
    const double lo = hi * 1e-6;  // six decades, as in the slices
    id.rows = {{lo, lo}, {hi, hi}};
    const std::string range = "[" + std::to_string(lo) + ":" + std::to_string(2 * hi) + "]";
    figures.push_back({{{name + ": every " + std::to_string(step) + " of " + std::to_string(n) +
                             " fitted samples",
                         "data: f cos theta_i (luminance)",
                         "fit: f cos theta_i (luminance)",
                         "set logscale xy\nset size ratio -1\nset format xy '%.0e'\nset xrange " +
                             range + "\nset yrange " + range + "\n",
                         {pts, id},
                         false}},
                       prefix.string() + "_scatter.png",
                       620,
                       600});
  }
  return figures;
}

void write_fit_figures(const measured::Table& table, double cutoff_deg, const Material& m,
                       const fit::Slice* slice, const std::string& name,
                       const std::filesystem::path& prefix) {
  std::vector<tools::Figure> figures = scatter_figure(table, cutoff_deg, m, name, prefix);
  if (slice) figures.insert(figures.begin(), slice_figure(*slice, name, prefix));
  tools::write_plots(figures);  // drawn at the same time
}

// The fit's summary on stderr: the parameters with their sigmas, the metrics, the comparison
// with Lambert, and a warning for every parameter at a limit, a poor fit or a failed energy check.
/// The fitted material's parameters, each with its sigma (and where a sigma is no error bar, how
/// far it drifts), lobe by lobe.
void print_parameters(const fit::FitResult& r, const fit::Structure& lobes) {
  std::cerr << r.material.name << ": " << describe(r.material) << "\n";
  const std::vector<double> packed = fit::pack(lobes);
  const std::vector<bool> free = fit::free_parameters(lobes);
  auto sig = [&](int slot) {
    const std::string k = fit::parameter_name(slot);
    if (!r.sigma.contains(k)) return std::string();
    std::string t = " +- " + core::format_number(r.sigma[k].get<double>(), 2);
    for (const fit::SigmaDrift& d : r.sigma_drift)  // no error bar: the warning below says why
      if (d.slot == slot && d.factor > fit::FitResult::kSigmaDriftLimit)
        t += std::isfinite(d.factor)
                 ? " [drifts " + core::format_number(d.factor, 3) + "x]"
                 : " [singular " + core::format_number(d.at_sigmas) + " sigma away]";
    return t;
  };
  auto rgb = [&](int slot) {
    std::string t = "(";
    for (int c = 0; c < 3; ++c)
      t += (c ? ", " : "") + core::format_number(packed[static_cast<std::size_t>(slot + c)]) +
           sig(slot + c);
    return t + ")";
  };
  std::cerr << "  kd = " << rgb(fit::kKd) << "\n";
  for (std::size_t l = 0; l < lobes.size(); ++l) {
    const MaterialParams<double>& p = lobes[l];
    if (p.model != Model::cook_torrance) continue;
    const int base = fit::kParams * static_cast<int>(l);
    // one lobe: "  ks = ..."; several: "  lobe 2: ks = ..."
    const std::string lead = lobes.size() > 1 ? "  lobe " + std::to_string(l + 1) + ": " : "  ";
    std::cerr << lead << "ks = " << rgb(base + fit::kKs) << "\n"
              << std::string(lead.size(), ' ') << "alpha = " << core::format_number(p.alpha_x)
              << " (log alpha" << sig(base + fit::kLogAlphaX) << ")";
    if (p.alpha_x != p.alpha_y) std::cerr << ", alpha_y = " << core::format_number(p.alpha_y);
    std::cerr << "\n";
    // the fitted Fresnel parameters, shared or per channel (layout.hpp)
    std::string sep = std::string(lead.size(), ' ');
    for (int slot = base + fit::kFresnel0; slot < base + fit::kParams; ++slot)
      if (free[static_cast<std::size_t>(slot)]) {
        std::cerr << sep << fit::slot_label(p, slot - base) << " = "
                  << core::format_number(packed[static_cast<std::size_t>(slot)]) << sig(slot);
        sep = ", ";
      }
    if (sep == ", ") std::cerr << "\n";  // a line of Fresnel parameters was written
  }
}

/// The warnings a fit's result calls for: parameters at a bound or at the grid's floor, no
/// convergence, too few data for the model, sigmas that are no error bars, a poor fit.
void print_warnings(const fit::FitResult& r, const fit::Structure& lobes) {
  for (const auto& b : r.at_bound) {
    // the names the summary above prints
    std::string name = fit::slot_label(lobes, b.slot);
    if (b.slot % fit::kParams == fit::kLogAlphaX)
      name = b.slot < fit::kParams ? "alpha"
                                   : "lobe" + std::to_string(b.slot / fit::kParams + 1) + ".alpha";
    if (b.which == "grid floor")
      std::cerr << "brdfkit: warning: " << name << " = " << core::format_number(b.value, 3)
                << " is within one grid step of the start grid's floor "
                << core::format_number(b.limit)
                << ": the lobe may be narrower than the data resolve, and its sigma says little\n";
    else
      std::cerr << "brdfkit: warning: " << name << " = " << core::format_number(b.value, 4)
                << " is at its " << b.which << " bound " << core::format_number(b.limit)
                << ": the data may want a value beyond it, and its sigma is not a 1-sigma\n";
  }
  if (r.termination == "NO_CONVERGENCE")
    std::cerr << "brdfkit: warning: the fit did not converge in " << r.iterations
              << " iterations: the parameters are not at the cost's minimum, and their sigma is "
                 "not a minimum's\n";
  // a count short of the unknowns (fit.cpp's rule, on the counts it reports): any data fit; a
  // singular J^T J: they fit, but some parameter is not fixed by them
  const auto need = static_cast<std::size_t>(r.unknowns_per_channel);
  const bool counted = r.fitted_samples < need || r.distinct_directions < need;
  if (r.quality == "underdetermined")
    std::cerr << "brdfkit: the fit is UNDERDETERMINED: " << r.underdetermined
              << (counted ? "; the data cannot fix this model's parameters (its metrics say "
                            "nothing: fewer constraints than unknowns fit any data)"
                          : "; the data cannot fix this model's parameters")
              << ", so it is not graded\n";
  if (const std::string drift = fit::describe_drift(lobes, r.sigma_drift); !drift.empty())
    std::cerr << "brdfkit: warning: " << drift << "\n";
  if (r.quality == "poor")
    std::cerr << "brdfkit: warning: poor fit (RMS log ratio "
              << core::format_number(r.metrics.log_ratio_rms, 3)
              << " >= 0.5: fit and data differ by a typical factor above 1.65 over the lobe): "
                 "this model "
                 "cannot explain the data\n";
}

/// The fitted material's energy check, and the likely cause where it fails.
void print_energy(const montecarlo::CheckResult& energy, const fit::Structure& lobes) {
  if (energy.inconclusive)
    std::cerr << "brdfkit: the fitted material's energy check is INCONCLUSIVE: " << energy.detail
              << "\n";
  else if (!energy.passed) {
    std::cerr << "brdfkit: the fitted material FAILS the energy check: it reflects up to "
              << core::format_number(energy.value, 4) << " +- "
              << core::format_number(energy.std_error, 2) << " of the light it receives; "
              << energy.detail << "\n";
    // the usual cause: a Fresnel factor that reaches 1 at grazing (dielectric, Schlick) times
    // a ks above 1, which data brighter than that Fresnel at normal incidence ask for (a metal)
    for (const MaterialParams<double>& l : lobes)
      if (!term(l.fresnel).metal && std::max({l.ks.x, l.ks.y, l.ks.z}) > 1) {
        std::cerr << "  likely cause: ks = "
                  << core::format_number(std::max({l.ks.x, l.ks.y, l.ks.z}), 3)
                  << " > 1 with a Fresnel factor that reaches 1 at grazing incidence; for a "
                     "metal, fit a conductor template (per-channel n and k, e.g. "
                     "data/materials/gold_beckmann_smith.json as --model)\n";
        break;
      }
  } else
    std::cerr << "  energy check: pass (max " << core::format_number(energy.value, 5) << ")\n";
}

void print_summary(const fit::FitResult& r, const Material& templ, const fit::FitOptions& o,
                   const montecarlo::CheckResult& energy, std::size_t gamut) {
  const fit::Structure lobes = lobes_of(r.material);
  print_parameters(r, lobes);
  std::cerr << "  metrics: ngan-l2 " << core::format_number(r.metrics.ngan_l2, 4) << ", log "
            << core::format_number(r.metrics.log, 4) << ", cube-root "
            << core::format_number(r.metrics.cube_root, 4) << ", relative RMSE "
            << core::format_number(r.metrics.rel_rmse, 4) << ", RMS log ratio "
            << core::format_number(r.metrics.log_ratio_rms, 4) << " over " << r.metrics.samples
            << " samples ("
            << (r.quality == "underdetermined" ? "underdetermined, not graded"
                                               : r.quality + " fit on the RMS log ratio")
            << ")\n"
            << "  " << r.iterations << " iterations (" << r.termination << "), "
            << core::format_number(r.seconds, 3) << " s\n";
  if (templ.params.model == Model::cook_torrance)
    std::cerr << "  against a Lambert-only fit: " << fit::to_string(o.loss) << " loss ratio "
              << core::format_number(r.gain_over_lambert, 3) << " (Lambert relative RMSE "
              << core::format_number(r.lambert.rel_rmse, 3) << ")\n";
  if (gamut)
    std::cerr
        << "  note: " << gamut
        << " samples are outside the sRGB gamut (a negative channel after colour conversion); "
           "kd, ks >= 0 cannot follow them\n";
  print_warnings(r, lobes);
  print_energy(energy, lobes);
}

struct FitArgs {
  std::string data, model = "cook-torrance", loss = "log", robust = "none", out, image;
  double cutoff = 80;
  int threads = 0, starts = 4, lobes = 0;
  std::size_t first_pass = 20000;
  std::uint64_t seed = 1;
  bool json = false, verbose = false;
};

// The template --model names (a material JSON or a built-in), with --lobes applied; the
// template's own limits are the template's errors, not the data's.
Material fit_template(const FitArgs& a) {
  Material templ;
  if (std::filesystem::path(a.model).extension() == ".json") {
    templ = load_material(a.model);
  } else {
    try {
      templ = fit::default_template(a.model);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--model: ") + e.what());
    }
  }
  if (templ.lobes.size() + 1 > static_cast<std::size_t>(fit::kMaxFitLobes))
    throw core::InputError(a.model, "key \"lobes\"",
                           "the fitter takes at most " + std::to_string(fit::kMaxFitLobes) +
                               " specular lobes; the template has " +
                               std::to_string(templ.lobes.size() + 1));
  if (a.lobes > 0 && templ.params.model == Model::lambert)
    throw UsageError("--lobes: a Lambert template has no specular lobe");
  if (a.lobes > 0 && !templ.lobes.empty() &&
      static_cast<std::size_t>(a.lobes) != templ.lobes.size() + 1)
    throw UsageError("--lobes " + std::to_string(a.lobes) + ": the template " + a.model + " has " +
                     std::to_string(templ.lobes.size() + 1) + " lobes");
  if (a.lobes == 2 && templ.lobes.empty()) {  // a second lobe of the first one's form
    MaterialParams<double> second = templ.params;
    second.kd = Rgb<double>(0);
    templ.lobes.push_back(second);
  }
  return templ;
}

fit::FitOptions fit_options(const FitArgs& a, bool tty) {
  fit::FitOptions o;
  try {
    o.loss = fit::loss_from_string(a.loss);
    o.robust = fit::robust_from_string(a.robust);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  o.cutoff_deg = a.cutoff;
  o.threads = a.threads;
  o.starts = a.starts;
  o.first_pass = a.first_pass;
  if (tty) o.progress = [](const std::string& m) { std::cerr << "fit: " << m << "\n"; };
  return o;
}

// Each stage's wall time, with the progress (the fit's own stages say theirs).
struct Stages {
  bool tty;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  void operator()(const std::string& what) {
    const auto now = std::chrono::steady_clock::now();
    if (tty)
      std::cerr << "brdfkit fit: " << what << ": "
                << core::format_number(std::chrono::duration<double>(now - last).count(), 3)
                << " s\n";
    last = now;
  }
};

// The data as a table, and the MERL grid it came from where it is one. A MERL grid's table holds
// only the samples the fit keeps (Merl::to_table with the cut-off: the same samples as
// select_samples' in the same order, bit for bit); a Neural-BRDF network is fitted on the MERL
// grid it was trained from, noise-free.
struct FitData {
  std::optional<measured::Merl> merl;
  measured::Table table;
};
FitData read_fit_data(const std::filesystem::path& path, const std::string& name, double cutoff) {
  FitData d;
  if (path.extension() == ".binary") {
    d.merl = measured::Merl::read(path);
    d.table = d.merl->to_table(name, cutoff);
  } else if (measured::is_nbrdf_file(path)) {
    d.merl = measured::measure_merl(measured::read_nbrdf(path), measured::parse_grid("merl"));
    d.table = d.merl->to_table(name, cutoff);
  } else {
    d.table = measured::read_table(path);
  }
  return d;
}

// Named after the data it was fitted to, then the template it started from: gold_ggx data fitted
// from gold_beckmann_smith.json is "gold_ggx_gold", not the template's "gold".
std::string fitted_name(const std::filesystem::path& data, const Material& templ) {
  const bool builtin = templ.name.empty() || templ.name == "lambert_fit" ||
                       templ.name == "cook_torrance_fit" || templ.name == "ggx_fit";
  const std::string form = !builtin                               ? templ.name
                           : templ.params.model == Model::lambert ? "lambert"
                           : templ.name == "ggx_fit"              ? "ggx"
                                                                  : "cook_torrance";
  const std::string lobes =
      !builtin || templ.lobes.empty() ? "" : "_" + std::to_string(templ.lobes.size() + 1) + "lobes";
  return data.stem().string() + "_" + form + lobes;
}

// The residual image and its figures: PREFIX.exr, PREFIX_slices.png, PREFIX_scatter.png.
void write_residuals(const measured::Table& table, const fit::FitOptions& o, const Material& m,
                     std::optional<fit::Slice>& grid_slice, const std::string& prefix) {
  const bool from_grid = grid_slice.has_value();
  fit::Slice slice;
  if (from_grid) {
    slice = std::move(*grid_slice);
    fit::fill_model(slice, m);
  } else {
    slice = fit::residual_slice(fit::nearest_lookup(table), m);
  }
  write_slice(slice, prefix);
  if (tools::have_gnuplot())
    write_fit_figures(table, o.cutoff_deg, m, from_grid ? &slice : nullptr, m.name, prefix);
  else
    std::cerr << "brdfkit: warning: gnuplot not found: no " << prefix
              << "_slices.png / _scatter.png figures\n";
}

/// The residual image's prefix: --image, else the output's name + "_residual"; empty: none.
std::string residual_prefix(const FitArgs& a) {
  if (!a.image.empty() || a.out.empty()) return a.image;
  const std::filesystem::path out(a.out);
  return (out.parent_path() / out.stem()).string() + "_residual";
}

/// The fit of the table; a template the data cannot take is bad input, naming the data file.
fit::FitResult fit_table(measured::Table& table, bool grid, const Material& templ,
                         const fit::FitOptions& o, const std::string& data) {
  try {
    if (!grid) return fit::fit(table, templ, o);
    // the table is read only by the fit and the scatter figure (the slices and residual image
    // interpolate the MERL grid), which takes the fitted samples anyway: it holds only those,
    // and their weights are normalised in place (no copy: ~100 MB of fresh memory)
    fit::select_samples_in_place(table, o.cutoff_deg);
    return fit::fit_selected(table, templ, o);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(data, "", e.what());
  }
}

int run_fit(const FitArgs& a) {
  const std::filesystem::path data_path = a.data;
  if (!measured::is_measured_file(data_path) && !measured::is_nbrdf_file(data_path))
    throw core::InputError(
        a.data, "", "unknown data format (expected .binary, .astm, .csv, .dat, .alta or .h5)");
  Material templ = fit_template(a);
  const bool tty = ::isatty(2) || a.verbose;
  const fit::FitOptions o = fit_options(a, tty);
  Stages stage{tty};

  FitData d = read_fit_data(data_path, a.data, o.cutoff_deg);
  measured::Table& table = d.table;
  const std::string prefix = residual_prefix(a);
  // a MERL grid's slice interpolates the grid: its data looked up now, and the grid (35 MB)
  // freed before the fit, whose prepared samples then reuse its pages (fresh memory costs most
  // on a first run)
  const bool grid = d.merl.has_value();
  std::optional<fit::Slice> grid_slice;
  if (grid && !prefix.empty())
    grid_slice =
        fit::data_slice([&](const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) {
          return d.merl->lookup_interpolated(wi, wo, f);
        });
  d.merl.reset();
  // of all the file's samples, before selection (a MERL table flags none: its values are the
  // file's RGB as stored)
  const std::size_t gamut = fit::out_of_gamut_samples(table);
  stage("read the data");
  // the file's SHA-256 for the fit block, on its own thread while the fit runs (0.03 s for a
  // MERL file; the fit's first pass and starts leave a core partly idle)
  std::future<std::string> data_sha256 =
      std::async(std::launch::async, [&data_path] { return fit::sha256_file(data_path); });
  fit::FitResult r = fit_table(table, grid, templ, o, a.data);
  stage("fit");
  r.material.name = fitted_name(data_path, templ);
  // energy check of the fitted material, on its own thread while the fit block, the residual
  // image and its figures are made (most of that is waiting for the two gnuplot processes); its
  // result does not depend on the threads it shares the cores with
  const AnalyticBrdf fitted(r.material);
  montecarlo::CheckOptions co;
  co.seed = a.seed;
  co.albedo_sigma = 1e-3;
  std::future<montecarlo::CheckResult> energy_check;
  {
    // the check's threads leave SIGINT, SIGTERM and SIGHUP to this one, which registers the
    // temporaries and gnuplot processes the handler must see (core/io.hpp)
    const core::detail::CleanupSignalsBlocked blocked;
    energy_check = std::async(std::launch::async,
                              [&fitted, &co] { return montecarlo::check_energy(fitted, co); });
  }

  nlohmann::json fj = fit::fit_block(r, templ, o, table, data_path, gamut, data_sha256.get());
  stage("fit block (with the data's SHA-256)");
  core::OutputTransaction outputs;  // the material and its residual images, all or none
  if (!prefix.empty()) write_residuals(table, o, r.material, grid_slice, prefix);
  stage("wrote the residual image and its figures (the energy check alongside)");
  const montecarlo::CheckResult energy = energy_check.get();
  stage("energy check (what was left of it)");
  fj["energy_check"] = {{"state", energy.state()},       {"passed", energy.passed},
                        {"max_energy", energy.value},    {"std_error", energy.std_error},
                        {"threshold", energy.threshold}, {"detail", energy.detail}};
  r.material.fit = fj;
  const nlohmann::json out = material_to_json(r.material);
  if (!a.out.empty()) core::write_file_atomically(a.out, json_text(out));
  outputs.commit();
  stage("wrote the material");
  if (a.json) std::cout << json_text(out);
  print_summary(r, templ, o, energy, gamut);
  return energy.passed && r.quality != "underdetermined" ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_fit(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Fit a material to measured data with Ceres. Writes the material JSON with a \"fit\" block "
      "(data hash, loss, cut-off, every metric, 1-sigma per parameter, iterations, time) and a "
      "residual image (theta_h x theta_d slice at phi_d = 90 deg: data | fit | relative error) "
      "as EXR, with its figures (PNG): that slice of the data, the fit and their log ratio for "
      "a dense table, and the fit against the data sample by sample. Exit 1 if the fitted "
      "material fails the energy check.");
  cmd->add_option(
         "DATA", a->data,
         "measured data: .binary (MERL), .astm, .csv, .dat/.alta, or a Neural-BRDF network "
         "(.h5, tabulated on the MERL grid)")
      ->required();
  cmd->add_option("--model", a->model,
                  "template: lambert | cook-torrance | ggx | a material JSON file")
      ->capture_default_str();
  cmd->add_option("--lobes", a->lobes,
                  "specular lobes to fit (1 or 2; default: the template's). With a one-lobe "
                  "template, --lobes 2 adds a second lobe of the same form; a template with "
                  "several lobes (\"lobes\" in its JSON) gives each lobe its own form")
      ->check(CLI::Range(1, 2));
  cmd->add_option("--loss", a->loss, "ngan-l2 | log | cube-root")
      ->check(CLI::IsMember({"ngan-l2", "log", "cube-root"}))
      ->capture_default_str();
  cmd->add_option(
         "--robust", a->robust,
         "robust loss per residual: none | huber:a | cauchy:a | soft_l1:a (a in the loss's units)")
      ->capture_default_str();
  cmd->add_option("--cutoff", a->cutoff, "ignore samples with theta_i or theta_o above (deg)")
      ->check(CLI::Range(1.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Ceres threads (0: all cores)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--starts", a->starts, "Levenberg-Marquardt starts from the alpha grid")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->add_option("--first-pass", a->first_pass, "stratified subsample for the starts (0: all)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the energy check")->capture_default_str();
  cmd->add_option("-o,--output", a->out, "fitted material JSON (default: print only)");
  cmd->add_option("--image", a->image,
                  "residual image prefix (default: the output's name + _residual)");
  cmd->add_flag("--json", a->json, "print the fitted material JSON on stdout");
  cmd->add_flag("-v,--verbose", a->verbose, "progress on stderr even when it is not a terminal");
  cmd->callback([a, &exit_code] { exit_code = run_fit(*a); });
}

void register_import(CLI::App& app, int& exit_code) {
  struct Args {
    std::string file, name, out;
    bool as_published = false, list = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Import a published Cook-Torrance fit (Ngan et al. 2005 or Loew et al. 2012, bbm .fit "
      "format) as a material, converted to brdfkit's convention (denominator 4) without changing "
      "f.");
  cmd->add_option("FIT", a->file,
                  "a NganCookTorrance or LowCookTorrance .fit file (data/published_fits/)")
      ->required();
  cmd->add_option("NAME", a->name, "the material name (see --list)");
  cmd->add_flag("--list", a->list, "list the names in the file");
  cmd->add_flag("--as-published", a->as_published, "keep Ngan's pi denominator");
  cmd->add_option("-o,--output", a->out, "material JSON (default: stdout)");
  cmd->callback([a, &exit_code] {
    const bool low = fit::is_low_cook_torrance_file(a->file);
    if (a->list) {
      for (const auto& n : low ? fit::low_names(a->file) : fit::ngan_names(a->file))
        std::cout << n << "\n";
      exit_code = kExitOk;
      return;
    }
    if (a->name.empty()) throw UsageError("import: give a NAME or --list");
    if (low && a->as_published)
      throw UsageError(
          "--as-published: Loew's Beckmann D has no 1/pi, which no brdfkit distribution "
          "spells; the import keeps f with denominator 4 and ks x 4");
    const Material m = low ? fit::import_low_cook_torrance(a->file, a->name)
                           : fit::import_ngan_cook_torrance(a->file, a->name, a->as_published);
    const std::string text = json_text(material_to_json(m));
    if (a->out.empty())
      std::cout << text;
    else
      core::write_file_atomically(a->out, text);
    exit_code = kExitOk;
  });
}

}  // namespace brdfkit::cli
