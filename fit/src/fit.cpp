// The fit's driver (fit.hpp): the starts on a grid of alpha, each solved on a subsample with the
// albedos by linear least squares, the polish of the best on every sample, the sigmas, the
// metrics and the Lambert baseline. The solver is bounded_solve.cpp; the metrics and the sample
// selection, metrics.cpp; the options and templates, options.cpp.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <future>
#include <iterator>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <thread>

#include <Eigen/Dense>

#include "bounded_solve.hpp"
#include "brdfkit/brdf/batch.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/core/huge_pages.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/linear_convergence.hpp"
#include "brdfkit/fit/residual.hpp"
#include "metrics.hpp"
#include "shape_lanes.hpp"

namespace brdfkit::fit {
namespace {

using Clock = std::chrono::steady_clock;
using detail::evaluate_with_floor;
using detail::log_ratio_floor;
using detail::on_bound;
using detail::solve_bounded;
using detail::Solved;

// Shapes S_c of every sample for given nonlinear parameters.
std::vector<std::array<double, 3>> shapes(const MaterialParams<double>& p,
                                          const std::vector<Prepared>& data) {
  std::vector<std::array<double, 3>> s(data.size());
  for (std::size_t j = 0; j < data.size(); ++j) specular_shapes(p, data[j], s[j].data());
  return s;
}

// Linear least squares for kd_c >= 0 and each lobe's ks_c >= 0 on the cosine-weighted L2 error,
// given each lobe's shapes S (lobe l's in shape[l]; none for Lambert), per channel: the best of
// the subsets of the terms whose unconstrained solution is nonnegative (the nonnegative optimum
// is one of them). Writes slots kKd + c and l kParams + kKs + c of x.
void linear_albedos(const measured::Table& sel,
                    const std::vector<const std::vector<std::array<double, 3>>*>& shape,
                    std::vector<double>& x) {
  const int k = 1 + static_cast<int>(shape.size());  // the terms: 1 / pi, then S_l
  for (int c = 0; c < 3; ++c) {
    double a[1 + kMaxFitLobes][1 + kMaxFitLobes] = {}, b[1 + kMaxFitLobes] = {};
    double u[1 + kMaxFitLobes];
    for (std::size_t j = 0; j < sel.samples.size(); ++j) {
      const auto& smp = sel.samples[j];
      const double w = smp.weight * smp.wi.z * smp.wi.z, y = sel.f(j)[c];
      u[0] = core::kInvPi;
      for (int l = 1; l < k; ++l) u[l] = (*shape[static_cast<std::size_t>(l - 1)])[j][c];
      for (int p = 0; p < k; ++p) {
        b[p] += w * u[p] * y;
        for (int q = 0; q < k; ++q) a[p][q] += w * u[p] * u[q];
      }
    }
    double best_err = 0, best[1 + kMaxFitLobes] = {};  // the empty subset: error 0
    for (unsigned set = 1; set < (1u << k); ++set) {
      int idx[1 + kMaxFitLobes], m = 0;
      for (int p = 0; p < k; ++p)
        if (set >> p & 1u) idx[m++] = p;
      // Gaussian elimination with partial pivoting on the subset's normal equations
      double g[1 + kMaxFitLobes][2 + kMaxFitLobes];
      for (int r = 0; r < m; ++r) {
        for (int q = 0; q < m; ++q) g[r][q] = a[idx[r]][idx[q]];
        g[r][m] = b[idx[r]];
      }
      bool ok = true;
      for (int col = 0; col < m && ok; ++col) {
        int piv = col;
        for (int r = col + 1; r < m; ++r)
          if (std::abs(g[r][col]) > std::abs(g[piv][col])) piv = r;
        if (!(std::abs(g[piv][col]) > 1e-300)) {
          ok = false;
          break;
        }
        std::swap(g[piv], g[col]);
        for (int r = col + 1; r < m; ++r) {
          const double f = g[r][col] / g[col][col];
          for (int q = col; q <= m; ++q) g[r][q] -= f * g[col][q];
        }
      }
      if (!ok) continue;
      double sol[1 + kMaxFitLobes] = {}, v[1 + kMaxFitLobes];
      for (int r = m - 1; r >= 0; --r) {
        double t = g[r][m];
        for (int q = r + 1; q < m; ++q) t -= g[r][q] * v[q];
        v[r] = t / g[r][r];
      }
      for (int r = 0; r < m; ++r) {
        if (!(v[r] >= 0)) ok = false;
        sol[idx[r]] = v[r];
      }
      if (!ok) continue;
      double err = 0;  // |A s - y|^2 less |y|^2
      for (int p = 0; p < k; ++p) {
        err -= 2 * sol[p] * b[p];
        for (int q = 0; q < k; ++q) err += sol[p] * a[p][q] * sol[q];
      }
      if (err < best_err) {
        best_err = err;
        for (int p = 0; p < k; ++p) best[p] = sol[p];
      }
    }
    x[kKd + c] = std::min(best[0], kKdParam.search.hi);
    for (int l = 1; l < k; ++l)
      x[kParams * (l - 1) + kKs + c] = std::min(best[l], kKsParam.search.hi);
  }
}

double loss_value(const Structure& s, const std::vector<Prepared>& data,
                  const std::vector<double>& x, const FitOptions& o) {
  ceres::CostFunction* cf = make_block_cost(s, o.loss, data.data(), data.size(), o.robust);
  std::vector<double> r(3 * data.size());
  const double* params[] = {x.data()};
  cf->Evaluate(params, r.data(), nullptr);
  delete cf;
  double sum = 0;
  for (double v : r) sum += v * v;
  return 0.5 * sum;
}

// Every k-th sample after sorting by theta_h: a subsample stratified by theta_h.
measured::Table stratified(const measured::Table& sel, std::size_t target) {
  if (target == 0 || sel.samples.size() <= target) return sel;
  // (cos theta_h, index) pairs, sorted by decreasing cos theta_h, ties by index (a stable order)
  std::vector<std::pair<double, std::size_t>> key(sel.samples.size());
  for (std::size_t i = 0; i < key.size(); ++i) {
    const Vec3<double> h = sel.samples[i].wi + sel.samples[i].wo;
    key[i] = {-h.z / std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z), i};
  }
  std::sort(key.begin(), key.end());
  measured::Table out = sel.without_samples();
  out.samples.reserve(target);
  const double step = static_cast<double>(sel.samples.size()) / static_cast<double>(target);
  double wsum = 0;
  for (std::size_t k = 0; k < target; ++k) {
    out.samples.push_back(sel.samples[key[static_cast<std::size_t>(k * step)].second]);
    wsum += out.samples.back().weight;
  }
  for (auto& s : out.samples) s.weight /= wsum;
  return out;
}

// Point g of the n-point start grid, log-spaced in [kGridAlphaMin, kGridAlphaMax].
double grid_alpha(int g, int n) {
  return kGridAlphaMin * std::pow(kGridAlphaMax / kGridAlphaMin, n > 1 ? g / double(n - 1) : 0.0);
}

// The free parameters at a bound: within max(1e-3 |bound|, 1e-6 of the range) of it (the solver
// stopped on it); and alpha below the start grid's second point (0.0081 for 12 points), where
// no grid point below brackets the minimum and a sparse grid (5 deg steps) has no sample on
// the lobe's flanks.
std::vector<AtBound> find_at_bound(const Structure& s, const std::vector<double>& x,
                                   const FitOptions& o) {
  double lo[kMaxSlots], hi[kMaxSlots];
  parameter_bounds(s, lo, hi);
  const std::vector<bool> free = free_parameters(s);
  std::vector<AtBound> out;
  for (int i = 0; i < slot_count(s); ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const std::string name = parameter_name(i);
    const bool log_alpha = i % kParams == kLogAlphaX || i % kParams == kLogAlphaY;
    auto near = [&](double b) { return on_bound(x[i], b, lo[i], hi[i]); };
    auto value = [&](double v) { return log_alpha ? std::exp(v) : v; };
    if (near(lo[i]))
      out.push_back({name, i, value(x[i]), value(lo[i]), "lower"});
    else if (near(hi[i]))
      out.push_back({name, i, value(x[i]), value(hi[i]), "upper"});
    else if (log_alpha && o.alpha_grid > 1 && x[i] < std::log(grid_alpha(1, o.alpha_grid)))
      out.push_back({name, i, value(x[i]), kGridAlphaMin, "grid floor"});
  }
  return out;
}

}  // namespace

namespace {

// Whether two lobes' templates differ only in alpha and ks: then the lobes are interchangeable,
// and the fit orders them by alpha (the sharper first).
bool same_form(const MaterialParams<double>& a, const MaterialParams<double>& b) {
  return a.distribution == b.distribution && a.masking == b.masking &&
         a.smith_form == b.smith_form && a.fresnel == b.fresnel &&
         a.schlick_cosine == b.schlick_cosine && a.denominator == b.denominator &&
         a.fresnel_rgb == b.fresnel_rgb && a.isotropic() == b.isotropic();
}

// Interchangeable lobes (same_form) in the order of their alpha_x, in x, and in the slot
// indices `hold` (sorted) when given.
void order_lobes(const Structure& s, std::vector<double>& x, std::vector<int>* hold = nullptr) {
  if (s.size() != 2 || !same_form(s[0], s[1])) return;
  if (x[kParams + kLogAlphaX] >= x[kLogAlphaX]) return;
  for (int k = kKs; k < kParams; ++k) std::swap(x[k], x[kParams + k]);
  if (!hold) return;
  for (int& i : *hold)
    if (i % kParams >= kKs) i = i < kParams ? i + kParams : i - kParams;
  std::sort(hold->begin(), hold->end());
}

}  // namespace

namespace {

// One point of the start grid: an alpha per lobe (and its grid index), the linear albedos solved
// there (x) and the loss at x.
struct GridPoint {
  std::vector<double> alphas;  // per lobe
  std::vector<int> at;         // grid indices per lobe
  double cost;
  std::vector<double> x;
};

/// The start grid over alpha (for two lobes, over pairs of alphas; interchangeable lobes with
/// alpha increasing), the linear albedos solved at each point on the first pass's samples.
std::vector<GridPoint> alpha_grid(const Structure& structure, const measured::Table& first,
                                  const std::vector<Prepared>& first_data, const FitOptions& o) {
  const std::vector<double> x0 = pack(structure);
  std::vector<GridPoint> grid;
  const std::size_t nlobes = structure.size();
  const bool lambert = structure[0].model == Model::lambert;
  const int ng = lambert ? 1 : std::max(1, o.alpha_grid);
  auto log_alpha = [](double a) {
    return std::log(std::clamp(a, kAlphaParam.search.lo, kAlphaParam.search.hi));
  };
  if (lambert) {
    std::vector<double> x = x0;
    linear_albedos(first, {}, x);
    grid.push_back({{structure[0].alpha_x}, {0}, loss_value(structure, first_data, x, o), x});
  } else {
    // each lobe's shapes at each grid alpha, computed once
    std::vector<std::vector<std::vector<std::array<double, 3>>>> sh(nlobes);
    for (std::size_t l = 0; l < nlobes; ++l)
      for (int g = 0; g < ng; ++g) {
        MaterialParams<double> q = structure[l];
        q.alpha_x = q.alpha_y = std::exp(log_alpha(grid_alpha(g, ng)));
        update_derived(q);
        sh[l].push_back(shapes(q, first_data));
      }
    const bool ordered = nlobes == 2 && same_form(structure[0], structure[1]);
    std::vector<int> at(nlobes, 0);
    // every combination of grid points, one per lobe (interchangeable lobes: alpha increasing)
    for (;;) {
      bool take = true;
      for (std::size_t l = 1; l < nlobes; ++l) take = take && (!ordered || at[l] > at[l - 1]);
      if (take) {
        std::vector<double> x = x0, alphas;
        std::vector<const std::vector<std::array<double, 3>>*> s;
        for (std::size_t l = 0; l < nlobes; ++l) {
          const double a = grid_alpha(at[l], ng);
          alphas.push_back(a);
          x[kParams * l + kLogAlphaX] = x[kParams * l + kLogAlphaY] = log_alpha(a);
          s.push_back(&sh[l][static_cast<std::size_t>(at[l])]);
        }
        linear_albedos(first, s, x);
        grid.push_back({alphas, at, loss_value(structure, first_data, x, o), x});
      }
      std::size_t l = 0;
      while (l < nlobes && ++at[l] == ng) at[l++] = 0;
      if (l == nlobes) break;
    }
  }
  return grid;
}

/// The grid points the starts run from: the best, then each next best at least two grid steps
/// from every one chosen (in some lobe's alpha), up to `starts` of them (at least one).
std::vector<std::size_t> chosen_starts(const std::vector<GridPoint>& grid, int starts) {
  std::vector<std::size_t> order(grid.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return grid[a].cost < grid[b].cost; });
  std::vector<std::size_t> chosen;
  for (std::size_t k : order) {
    if (static_cast<int>(chosen.size()) >= std::max(1, starts)) break;
    bool far = true;
    for (std::size_t c : chosen) {
      int d = 0;
      for (std::size_t l = 0; l < grid[k].at.size(); ++l)
        d = std::max(d, std::abs(grid[k].at[l] - grid[c].at[l]));
      far = far && d > 1;
    }
    if (far) chosen.push_back(k);
  }
  return chosen;
}

/// A fit the data cannot determine is not graded good, fair or poor, however small its
/// residual: fewer
/// samples, or fewer distinct (wi, wo) pairs, than the free parameters that act on one colour
/// channel (a sample gives one equation per channel: kd_r and ks_r are fixed by the red values
/// alone, alpha and a shared eta by every channel), or a singular J^T J (a sigma that is not
/// finite). Distinct pairs are counted only up to that number + 1.
/// Sets res's free_parameters, unknowns_per_channel, fitted_samples, distinct_directions, and
/// where the fit is underdetermined its quality and the reason.
void judge_identifiability(const Structure& structure, const measured::Table& sel, bool covariance,
                           FitResult& res) {
  const std::vector<bool> free = free_parameters(structure);
  res.free_parameters = static_cast<int>(std::count(free.begin(), free.end(), true));
  int shared = 0, per_channel[3] = {0, 0, 0};
  for (std::size_t slot = 0; slot < free.size(); ++slot) {
    if (!free[slot]) continue;
    const int k = static_cast<int>(slot) % kParams;
    const MaterialParams<double>& lobe = structure[slot / kParams];
    if (k < kLogAlphaX)
      ++per_channel[k % 3];  // kd, ks
    else if (k >= kFresnel0 && fresnel_per_channel(lobe, (k - kFresnel0) / 3))
      ++per_channel[(k - kFresnel0) % 3];
    else
      ++shared;
  }
  res.unknowns_per_channel = shared + *std::max_element(per_channel, per_channel + 3);
  res.fitted_samples = sel.samples.size();
  std::vector<const measured::Sample*> seen;
  for (const measured::Sample& smp : sel.samples) {
    if (seen.size() > static_cast<std::size_t>(res.unknowns_per_channel)) break;
    const bool again = std::any_of(seen.begin(), seen.end(), [&](const measured::Sample* q) {
      return q->wi == smp.wi && q->wo == smp.wo;
    });
    if (!again) seen.push_back(&smp);
  }
  res.distinct_directions = seen.size();
  std::string why;
  const auto need = static_cast<std::size_t>(res.unknowns_per_channel);
  const std::string unknowns = std::to_string(need) + " free parameters per colour channel (" +
                               std::to_string(res.free_parameters) + " in all)";
  if (res.fitted_samples < need)
    why = std::to_string(res.fitted_samples) + " samples for " + unknowns;
  else if (res.distinct_directions < need)
    why = std::to_string(res.distinct_directions) + " distinct (wi, wo) pairs for " + unknowns;
  else if (covariance && res.sigma.is_object() && res.sigma.contains("error"))
    why = res.sigma["error"].get<std::string>();
  else if (covariance)
    for (auto it = res.sigma.begin(); it != res.sigma.end() && why.empty(); ++it)
      if (!it->is_number() || !std::isfinite(it->get<double>()))
        why = "the sigma of " + it.key() + " is not finite (J^T J is singular there)";
  if (!why.empty()) {
    res.quality = "underdetermined";
    res.underdetermined = why;
  }
}

/// The Lambert-only material fitted to the first pass's samples: the baseline a fit is judged
/// against (FitResult::gain_over_lambert).
Material lambert_baseline(const measured::Table& first, const std::vector<Prepared>& first_data,
                          const FitOptions& o) {
  Material lambert_fit;
  lambert_fit.params.model = Model::lambert;
  const Structure ls{lambert_fit.params};
  std::vector<double> lx = pack(ls);
  linear_albedos(first, {}, lx);
  const Solved lp = solve_bounded(ls, first_data, lx, o, o.max_iterations, 1e-10);
  return unpack_material(lambert_fit, lp.x);
}

/// The template's lobes as the fit takes them (its derived parameters set), or why it cannot:
/// an invalid template, more lobes than the fitter takes, a robust loss without a scale, an
/// anisotropic template for a MERL table.
Structure fit_structure(const Material& templ, const measured::Table& data, const FitOptions& o) {
  validate(templ);
  if (templ.lobes.size() + 1 > static_cast<std::size_t>(kMaxFitLobes))
    throw std::invalid_argument("the fitter takes at most " + std::to_string(kMaxFitLobes) +
                                " specular lobes; the template has " +
                                std::to_string(templ.lobes.size() + 1));
  if (o.robust.kind != Robust::Kind::none && !(o.robust.scale > 0 && std::isfinite(o.robust.scale)))
    throw std::invalid_argument("robust loss " + to_string(o.robust) +
                                ": the scale must be a finite number > 0");
  Structure structure = lobes_of(templ);
  for (MaterialParams<double>& l : structure) {
    if (data.format == "merl" && l.model == Model::cook_torrance && !l.isotropic())
      throw std::invalid_argument(
          "MERL tables are isotropic by their format (there is no phi_h): an anisotropic "
          "template cannot be identified from them; use an isotropic one");
    update_derived(l);
  }
  return structure;
}

/// The fit's sigma (sandwich_sigma, on the polish's J^T J where it kept one), the parameters at a
/// bound, and how far each sigma holds (sigma_drift) into res.
void sigma_stage(const Structure& structure, const std::vector<Prepared>& all, const Solved& pr,
                 const FitOptions& o, const std::function<void(const std::string&)>& say,
                 FitResult& res) {
  nlohmann::json sigma;
  if (o.covariance) {
    sigma = sandwich_sigma(structure, all, pr.x, o, pr.jtj.empty() ? nullptr : &pr.jtj);
    res.jtj_from_polish = !pr.jtj.empty();
    say("covariance done");
  }
  res.sigma = sigma;
  res.at_bound = find_at_bound(structure, pr.x, o);
  if (o.covariance && sigma.is_object() && !sigma.contains("error")) {
    std::vector<int> skip;
    for (const AtBound& b : res.at_bound) skip.push_back(b.slot);
    res.sigma_drift = sigma_drift(structure, all, pr.x, sigma, skip, o, FitResult::kSigmaDriftAt);
    say("sigma drift done");
  }
}

/// LM from each chosen grid point on the first pass's samples (each start's result, and what it
/// held on a bound, appended); returns the index of the start of least cost.
std::size_t run_starts(const Structure& structure, const std::vector<Prepared>& first_data,
                       const std::vector<GridPoint>& grid, const std::vector<std::size_t>& chosen,
                       const FitOptions& o, const std::function<void(const std::string&)>& say,
                       std::vector<StartResult>& starts,
                       std::vector<std::vector<int>>& start_hold) {
  for (std::size_t k : chosen) {
    Solved st =
        solve_bounded(structure, first_data, grid[k].x, o, o.max_iterations, kStartTolerance);
    order_lobes(structure, st.x, &st.hold);
    starts.push_back({grid[k].alphas[0], st.cost, st.x, st.iterations, grid[k].alphas});
    start_hold.push_back(st.hold);
    std::string alphas;
    for (double a : grid[k].alphas) alphas += (alphas.empty() ? "" : ", ") + std::to_string(a);
    say("start alpha " + alphas + ": cost " + std::to_string(st.cost) + " after " +
        std::to_string(st.iterations) + " iterations");
  }
  return static_cast<std::size_t>(
      std::min_element(starts.begin(), starts.end(),
                       [](const StartResult& a, const StartResult& b) { return a.cost < b.cost; }) -
      starts.begin());
}

/// The polish on every selected sample, from the first pass's optimum (a few Gauss-Newton steps
/// from the full-data one), holding what that start held on a bound. Not an optimum yet after
/// o.polish_iterations (a long, nearly flat valley: brushed aluminium at two light positions took
/// 29), its sigma would be a slope's, not a minimum's: it goes on, for up to 4x more; a fit still
/// not converged says so (FitResult::termination; the CLI warns).
Solved polish(const Structure& structure, const std::vector<Prepared>& all,
              const std::vector<double>& start, const std::vector<int>& hold, const FitOptions& o,
              const std::function<void(const std::string&)>& say) {
  Solved pr = solve_bounded(structure, all, start, o, o.polish_iterations, kPolishTolerance, &hold);
  if (pr.termination != "NO_CONVERGENCE") return pr;
  say("polish: not converged after " + std::to_string(pr.iterations) +
      " iterations; going on for up to " + std::to_string(4 * o.polish_iterations));
  Solved more =
      solve_bounded(structure, all, pr.x, o, 4 * o.polish_iterations, kPolishTolerance, &pr.hold);
  more.iterations += pr.iterations;
  return more;
}

// fit() and fit_selected(): `selected` says that data is select_samples' already
FitResult fit_table(const measured::Table& data, bool selected, const Material& templ,
                    const FitOptions& o) {
  const auto t0 = Clock::now();
  auto say = [&](const std::string& m) {
    if (o.progress)
      o.progress(
          "[" +
          std::to_string(std::chrono::duration<double>(Clock::now() - t0).count()).substr(0, 5) +
          " s] " + m);
  };
  const Structure structure = fit_structure(templ, data, o);
  const bool lambert = structure[0].model == Model::lambert;
  std::optional<measured::Table> copy;
  if (!selected) copy = select_samples(data, o.cutoff_deg);
  const measured::Table& sel = selected ? data : *copy;
  // the polish's samples, prepared on their own thread while the first pass and the starts run
  // (on a few thousand samples, they leave a core partly idle); stratified() returns all of the
  // samples, and they are the first pass's, unless it subsamples
  const bool subsampled = o.first_pass != 0 && sel.samples.size() > o.first_pass;
  std::future<std::vector<Prepared>> all_async;
  if (subsampled)
    all_async = std::async(std::launch::async, [&sel, &o] { return prepare(sel, o.loss); });
  const measured::Table first = stratified(sel, o.first_pass);
  const std::vector<Prepared> first_data = prepare(first, o.loss);
  say("data: " + std::to_string(sel.samples.size()) + " samples within " +
      std::to_string(o.cutoff_deg) + " deg; first pass on " + std::to_string(first.samples.size()));
  // the metrics' floor depends on the data only: found on its own thread while the starts,
  // which leave a core partly idle, run (a weighted median of 909,696 values: 0.03 s)
  std::future<double> lift_async =
      std::async(std::launch::async, [&sel] { return log_ratio_floor(sel); });

  // 1. grid over alpha (for two lobes, over pairs of alphas), the linear albedos solved at each
  const std::vector<GridPoint> grid = alpha_grid(structure, first, first_data, o);
  // 2. LM from the best grid points, at least two grid steps apart (in some lobe's alpha)
  const std::vector<std::size_t> chosen = chosen_starts(grid, o.starts);
  FitResult res;
  std::vector<std::vector<int>> start_hold;  // per start: the parameters it held on a bound
  const std::size_t best_k =
      run_starts(structure, first_data, grid, chosen, o, say, res.starts, start_hold);
  const StartResult& best = res.starts[best_k];
  // 3. polish on every selected sample
  const std::vector<Prepared> all = subsampled ? all_async.get() : first_data;
  Solved pr = polish(structure, all, best.params, start_hold[best_k], o, say);
  const std::vector<double> unordered = pr.x;
  order_lobes(structure, pr.x);
  if (pr.x != unordered || !o.reuse_polish_jtj) pr.jtj.clear();  // swapped lobes: so its slots
  if (std::getenv("BRDFKIT_CERES_REPORT")) say(pr.last.FullReport());
  res.iterations = pr.iterations;
  res.termination = pr.termination;
  say("polish on " + std::to_string(all.size()) + " samples: cost " + std::to_string(pr.cost) +
      ", " + std::to_string(res.iterations) + " iterations, " + res.termination);

  // 4. 1-sigma of the free parameters (sandwich_sigma), and how far each holds
  sigma_stage(structure, all, pr, o, say, res);
  res.material = unpack_material(templ, pr.x);
  // the Lambert-only baseline, fitted on the first-pass samples, judged on all with the fit
  const Material lambert_fit = lambert ? Material{} : lambert_baseline(first, first_data, o);
  const double lift = lift_async.get();
  const std::vector<Metrics> metrics =
      lambert ? evaluate_with_floor(sel, {&res.material}, lift)
              : evaluate_with_floor(sel, {&res.material, &lambert_fit}, lift);
  res.metrics = metrics[0];
  say(lambert ? "metrics" : "metrics, and the Lambert baseline's");
  // graded on a metric that weighs the whole lobe (fit.hpp, Metrics::log_ratio_rms), not on
  // rel_rmse, which a few peak samples carry: cayman's fit has rel_rmse 0.02 with its diffuse
  // 5-1000x the data off the specular peak
  res.quality = res.metrics.log_ratio_rms < FitResult::kGoodBelow   ? "good"
                : res.metrics.log_ratio_rms < FitResult::kFairBelow ? "fair"
                                                                    : "poor";
  judge_identifiability(structure, sel, o.covariance, res);
  if (!lambert) {
    res.lambert = metrics[1];
    auto pick = [&](const Metrics& m) {
      return o.loss == Loss::ngan_l2 ? m.ngan_l2 : o.loss == Loss::log ? m.log : m.cube_root;
    };
    res.gain_over_lambert = pick(res.lambert) > 0 ? pick(res.metrics) / pick(res.lambert) : 0;
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace

std::string describe_drift(const Structure& structure, const std::vector<SigmaDrift>& drift) {
  std::string list;
  int n = 0;
  double at = FitResult::kSigmaDriftAt;
  for (const SigmaDrift& d : drift) {
    if (!(d.factor > FitResult::kSigmaDriftLimit)) continue;
    list += (n ? ", " : "") + slot_label(structure, d.slot) + " (" +
            (std::isfinite(d.factor) ? core::format_number(d.factor, 3) + "x" : "singular") +
            (d.along_slot != d.slot ? " on " + slot_label(structure, d.along_slot) + "'s" : "") +
            ")";
    at = d.at_sigmas, ++n;
  }
  if (n == 0) return {};
  const std::string t = core::format_number(at);
  return std::string(n == 1 ? "the sigma of " : "the sigmas of ") + list +
         (n == 1 ? " is no error bar" : " are no error bars") +
         ": J^T J formed again at the ends of a profile, " + t +
         " sigma away, changes the sigma by more than " +
         core::format_number(FitResult::kSigmaDriftLimit) +
         "x or is singular there: the cost's valley bends or widens within " + t + " sigma";
}

FitResult fit(const measured::Table& data, const Material& templ, const FitOptions& o) {
  return fit_table(data, false, templ, o);
}

FitResult fit_selected(const measured::Table& selected, const Material& templ,
                       const FitOptions& o) {
  const double c = std::cos(o.cutoff_deg * core::kPi / 180);
  for (std::size_t i = 0; i < selected.samples.size(); ++i)
    if (!measured::fitted_sample(selected.samples[i], c))
      throw std::invalid_argument("fit_selected: sample " + std::to_string(i) +
                                  " is not one select_samples keeps (valid, within the " +
                                  std::to_string(o.cutoff_deg) + " deg cut-off, weight > 0)");
  if (selected.samples.empty())
    throw std::invalid_argument("no valid samples within the " + std::to_string(o.cutoff_deg) +
                                " deg cut-off");
  return fit_table(selected, true, templ, o);
}

}  // namespace brdfkit::fit
