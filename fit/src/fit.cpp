#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <iterator>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <thread>

#include <Eigen/Dense>

#include "brdfkit/brdf/batch.hpp"
#include "brdfkit/core/huge_pages.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/linear_convergence.hpp"
#include "brdfkit/fit/residual.hpp"
#include "shape_lanes.hpp"

namespace brdfkit::fit {
namespace {

using Clock = std::chrono::steady_clock;

struct Problem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double> x;
  std::vector<BlockTap> taps;  ///< one per residual block, in block order (residual.hpp)
};

// hold: free parameters held where they are (on a bound: the active set, solve_bounded)
Problem build(const Structure& s, const std::vector<Prepared>& data, const std::vector<double>& x0,
              const FitOptions& o, const std::vector<int>& hold = {}) {
  Problem pr;
  pr.problem = std::make_unique<ceres::Problem>();
  pr.x = x0;
  double* x = pr.x.data();
  const int n = slot_count(s);
  pr.problem->AddParameterBlock(x, n);
  std::vector<bool> free = free_parameters(s);
  for (int i : hold) free[static_cast<std::size_t>(i)] = false;
  std::vector<int> fixed;
  for (int i = 0; i < n; ++i)
    if (!free[static_cast<std::size_t>(i)]) fixed.push_back(i);
  if (static_cast<int>(fixed.size()) == n) {
    pr.problem->SetParameterBlockConstant(x);
  } else if (!fixed.empty()) {
    pr.problem->SetManifold(x, new ceres::SubsetManifold(n, fixed));
  }
  double lo[kMaxSlots], hi[kMaxSlots];
  parameter_bounds(s, lo, hi);
  for (int i = 0; i < n; ++i)
    if (free[static_cast<std::size_t>(i)]) {
      pr.problem->SetParameterLowerBound(x, i, lo[i]);
      pr.problem->SetParameterUpperBound(x, i, hi[i]);
    }
  // Compressed blocks (residual.cpp): the same LM steps as 3 rows per sample, at 15 rows per
  // block. The robust loss is applied per residual inside the block.
  const std::size_t bs = std::max<std::size_t>(1, o.block_size);
  pr.taps.resize((data.size() + bs - 1) / bs);  // never resized again: the blocks point into it
  for (std::size_t b = 0; b < data.size(); b += bs)
    pr.problem->AddResidualBlock(
        make_block_cost(s, o.loss, data.data() + b, std::min(bs, data.size() - b), o.robust, true,
                        &pr.taps[b / bs]),
        nullptr, x);
  return pr;
}

// tolerance: relative cost change that ends a solve. Near the optimum a displacement of one
// sigma changes the cost by about 1/m relative (m residuals): with m ~ 1e4-1e6, 1e-9 stops within
// a few hundredths of a sigma. The starts use 1e-8: in the flat valleys of degenerate parameters
// (ks against a conductor's F level) LM otherwise crawls for 100 iterations.
// (solve_bounded below takes it.)

// Whether v sits on bound b of a parameter whose range is [lo, hi]: within max(1e-3 |b|, 1e-6
// of the range).
bool on_bound(double v, double b, double lo, double hi) {
  return std::abs(v - b) <= std::max(1e-3 * std::abs(b), 1e-6 * (hi - lo));
}

// The gradient of the loss at x, in every slot (no manifold, no bounds).
std::vector<double> loss_gradient(const Structure& s, const std::vector<Prepared>& data,
                                  std::vector<double> x, const FitOptions& o) {
  ceres::Problem p;
  p.AddParameterBlock(x.data(), slot_count(s));
  const std::size_t bs = std::max<std::size_t>(1, o.block_size);
  for (std::size_t b = 0; b < data.size(); b += bs)
    p.AddResidualBlock(
        make_block_cost(s, o.loss, data.data() + b, std::min(bs, data.size() - b), o.robust, true),
        nullptr, x.data());
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = resolved_threads(o);
  double cost = 0;
  std::vector<double> g;
  p.Evaluate(eo, &cost, nullptr, &g, nullptr);
  return g;
}

// The free parameters on a bound that the gradient pushes outward (moving them into the range
// would raise the loss), each set exactly onto its bound in x.
std::vector<int> outward_at_bound(const Structure& s, const std::vector<Prepared>& data,
                                  std::vector<double>& x, const FitOptions& o) {
  double lo[kMaxSlots], hi[kMaxSlots];
  parameter_bounds(s, lo, hi);
  const std::vector<bool> free = free_parameters(s);
  std::vector<int> at;
  for (int i = 0; i < slot_count(s); ++i)
    if (free[static_cast<std::size_t>(i)] &&
        (on_bound(x[i], lo[i], lo[i], hi[i]) || on_bound(x[i], hi[i], lo[i], hi[i])))
      at.push_back(i);
  if (at.empty()) return at;
  const std::vector<double> g = loss_gradient(s, data, x, o);
  std::vector<int> out;
  for (int i : at) {
    const bool lower = on_bound(x[i], lo[i], lo[i], hi[i]);
    if (lower ? g[static_cast<std::size_t>(i)] > 0 : g[static_cast<std::size_t>(i)] < 0) {
      x[i] = lower ? lo[i] : hi[i];
      out.push_back(i);
    }
  }
  return out;
}

struct Solved {
  std::vector<double> x;
  double cost = 0;
  int iterations = 0;  ///< over every round
  std::string termination;
  ceres::Solver::Summary last;  ///< the last round's
  std::vector<int> hold;        ///< the parameters held on a bound at the end (sorted)
  /// J^T J at x in every slot (row-major), where the last round's last Jacobian was evaluated
  /// at x itself (the usual end of a converged polish); else empty
  std::vector<double> jtj;
};

// Ends a solve when a free parameter that is not held sits on a bound after a step whose actual
// decrease fell short of its model's (the projection onto the bound is what spoils the model):
// solve_bounded holds it there. Not watched: those on a bound at the round's start that the
// gradient let go (`released`; nullptr: every one on a bound at the start, as in a solve's first
// round, whose hold the gradient or the caller chose). A parameter that reached its bound in an
// earlier round of the solve by steps that kept to their model, and was not held, is watched:
// exempt, it sat on the bound while every later step was projected onto it (a gold start's eta
// at 10 crawled for 26 iterations, to the iteration cap, at 2-35% of the predicted decrease).
class BoundReached : public ceres::IterationCallback {
 public:
  BoundReached(const Structure& s, const double* x, const std::vector<int>& hold,
               const std::vector<int>* released)
      : x_(x), n_(slot_count(s)) {
    parameter_bounds(s, lo_, hi_);
    const std::vector<bool> free = free_parameters(s);
    auto in = [](const std::vector<int>& v, int i) {
      return std::find(v.begin(), v.end(), i) != v.end();
    };
    for (int i = 0; i < n_; ++i) {
      const bool at_bound =
          on_bound(x[i], lo_[i], lo_[i], hi_[i]) || on_bound(x[i], hi_[i], lo_[i], hi_[i]);
      const bool exempt = at_bound && (released == nullptr || in(*released, i));
      watch_[i] = free[static_cast<std::size_t>(i)] && !exempt && !in(hold, i);
    }
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    // a step that gained at least a quarter of its model's decrease is not hurt by the
    // projection: a bound touched on the way (large early steps) stays free
    // (iteration 0 took no step)
    if (it.iteration == 0 || !it.step_is_successful || it.relative_decrease >= 0.25)
      return ceres::SOLVER_CONTINUE;
    for (int i = 0; i < n_; ++i)
      if (watch_[i] &&
          (on_bound(x_[i], lo_[i], lo_[i], hi_[i]) || on_bound(x_[i], hi_[i], lo_[i], hi_[i])))
        reached.push_back(i);
    return reached.empty() ? ceres::SOLVER_CONTINUE : ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  std::vector<int> reached;  ///< the parameters that reached a bound

 private:
  const double* x_;
  int n_;
  double lo_[kMaxSlots], hi_[kMaxSlots];
  bool watch_[kMaxSlots];
};

// Levenberg-Marquardt with an active set of bounds. Ceres projects a step that crosses a bound
// onto it, but its model still predicts the decrease of the unprojected step: with kd_b pinned
// at 0, every step of a MERL polish gained ~1% of the predicted decrease, the trust region
// halved each time, and the polish crawled for 23 iterations (the starts, 20 of their 35). So a
// parameter on a bound is held there, out of the model: from the start, those the gradient
// pushes outward; during a round, one on a bound after a step that fell well short of its model
// (BoundReached ends the round there). Holding every bound a step touches is too eager: a
// conductor's early steps touch eta's and k's bounds, and held there the fit ends in a corner. When
// a round converges, the gradient decides: a held parameter that it pulls inward (the loss falls
// moving it into the range) is released and the solve goes on; if none is, the point satisfies the
// bounds' optimality conditions and the solve ends (at most kRounds rounds).
// hold0: the parameters to hold from the start, instead of asking the gradient at x0 (the
// polish passes the best start's final set: its first round then saves a gradient on all the
// samples, 0.15 s on a MERL table, and the last round's check on all of them stands).
// A round that LinearConvergence ends goes on from the limit of its steps where that costs less,
// else from its last point (at most kLeaps times per solve).
Solved solve_bounded(const Structure& s, const std::vector<Prepared>& data,
                     const std::vector<double>& x0, const FitOptions& o, int max_iterations,
                     double tolerance, const std::vector<int>* hold0 = nullptr) {
  constexpr int kRounds = 8, kLeaps = 3;
  Solved r;
  r.x = x0;
  std::vector<int> hold = hold0 ? *hold0 : outward_at_bound(s, data, r.x, o);
  std::vector<int> released;  // those the last convergence check let go (BoundReached)
  int leaps = 0;
  std::vector<BlockTap> taps;  // the last round's
  for (int round = 0; round < kRounds + kLeaps && r.iterations < max_iterations; ++round) {
    Problem pr = build(s, data, r.x, o, hold);
    ceres::Solver::Options so =
        solver_options(resolved_threads(o), max_iterations - r.iterations, tolerance);
    BoundReached bound(s, pr.x.data(), hold, round == 0 ? nullptr : &released);
    so.callbacks.push_back(&bound);
    LinearConvergence linear(pr.x.data(), slot_count(s));
    if (leaps < kLeaps) so.callbacks.push_back(&linear);
    so.update_state_every_iteration = true;
    ceres::Solve(so, pr.problem.get(), &r.last);
    taps = std::move(pr.taps);  // the buffer moves, the blocks' pointers into it stay valid
    r.x = pr.x;
    r.cost = r.last.final_cost;
    r.iterations += static_cast<int>(r.last.iterations.size()) - 1;  // less iteration 0
    r.termination = ceres::TerminationTypeToString(r.last.termination_type);
    if (bound.reached.empty() && !linear.limit.empty()) {
      ++leaps;
      double lo[kMaxSlots], hi[kMaxSlots];
      parameter_bounds(s, lo, hi);
      std::vector<double> leap = linear.limit;
      for (int i = 0; i < slot_count(s); ++i) leap[i] = std::clamp(leap[i], lo[i], hi[i]);
      pr.x = leap;  // the parameter block Ceres evaluates
      double cost = 0;
      ceres::Problem::EvaluateOptions eo;
      eo.num_threads = resolved_threads(o);
      if (pr.problem->Evaluate(eo, &cost, nullptr, nullptr, nullptr) && cost < r.cost) {
        r.x = leap;
        r.cost = cost;
      }
      continue;  // solve on from there, with the same bounds held
    }
    if (!bound.reached.empty()) {  // hold them, solve on
      double lo[kMaxSlots], hi[kMaxSlots];
      parameter_bounds(s, lo, hi);
      for (int i : bound.reached) {
        r.x[i] = on_bound(r.x[i], lo[i], lo[i], hi[i]) ? lo[i] : hi[i];
        hold.push_back(i);
      }
      std::sort(hold.begin(), hold.end());
      continue;
    }
    // converged with `hold` held: keep those the gradient pushes outward, release the rest
    std::vector<int> keep = outward_at_bound(s, data, r.x, o);
    std::vector<int> next;
    std::set_intersection(hold.begin(), hold.end(), keep.begin(), keep.end(),
                          std::back_inserter(next));
    if (next == hold) break;
    released.clear();
    std::set_difference(hold.begin(), hold.end(), next.begin(), next.end(),
                        std::back_inserter(released));
    hold = std::move(next);
  }
  r.hold = hold;
  // J^T J, summed over the blocks in block order, if every block last saw the point returned
  const int n = slot_count(s);
  if (!taps.empty() &&
      std::all_of(taps.begin(), taps.end(), [&](const BlockTap& t) { return t.x == r.x; })) {
    r.jtj.assign(static_cast<std::size_t>(n * n), 0.0);
    for (const BlockTap& t : taps)
      for (std::size_t k = 0; k < r.jtj.size(); ++k) r.jtj[k] += t.jtj[k];
  }
  return r;
}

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

int resolved_threads(const FitOptions& o) {
  return o.threads > 0 ? o.threads
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ceres::Solver::Options solver_options(int threads, int max_iterations, double tolerance) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.num_threads = threads;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = tolerance;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = tolerance;
  so.logging_type = ceres::SILENT;
  if (std::getenv("BRDFKIT_CERES_TRACE")) {
    so.logging_type = ceres::PER_MINIMIZER_ITERATION;
    so.minimizer_progress_to_stdout = true;
  }
  // With bounds, Ceres' trust-region minimizer runs a projected Armijo line search on every
  // step (a cost and a full gradient, i.e. Jacobian, evaluation per trial; its own comment calls
  // it "not terribly effective", ceres-solver issue 187). The steps are still projected onto the
  // bounds without it; on a MERL polish it made 45 of 81 Jacobian evaluations.
  so.max_num_line_search_step_size_iterations = 0;
  return so;
}

std::string to_string(Loss l) {
  return l == Loss::ngan_l2 ? "ngan-l2" : l == Loss::log ? "log" : "cube-root";
}

Loss loss_from_string(const std::string& s) {
  if (s == "ngan-l2") return Loss::ngan_l2;
  if (s == "log") return Loss::log;
  if (s == "cube-root") return Loss::cube_root;
  throw std::invalid_argument("unknown loss \"" + s + "\" (ngan-l2 | log | cube-root)");
}

Robust robust_from_string(const std::string& s) {
  Robust r;
  if (s == "none") return r;
  const auto colon = s.find(':');
  const std::string kind = s.substr(0, colon);
  if (kind == "huber")
    r.kind = Robust::Kind::huber;
  else if (kind == "cauchy")
    r.kind = Robust::Kind::cauchy;
  else if (kind == "soft_l1")
    r.kind = Robust::Kind::soft_l1;
  else
    throw std::invalid_argument("unknown robust loss \"" + s +
                                "\" (none | huber:a | cauchy:a | soft_l1:a)");
  if (colon != std::string::npos) {
    // the whole scale must be a number: "huber:0.5junk" is a typo, not 0.5
    const std::string scale = s.substr(colon + 1);
    std::size_t used = 0;
    try {
      r.scale = std::stod(scale, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != scale.size()) r.scale = -1;
  }
  if (!(r.scale > 0 && std::isfinite(r.scale)))
    throw std::invalid_argument("robust loss \"" + s + "\": the scale must be a finite number > 0");
  return r;
}

std::string to_string(const Robust& r) {
  switch (r.kind) {
    case Robust::Kind::huber:
      return "huber:" + std::to_string(r.scale);
    case Robust::Kind::cauchy:
      return "cauchy:" + std::to_string(r.scale);
    case Robust::Kind::soft_l1:
      return "soft_l1:" + std::to_string(r.scale);
    default:
      return "none";
  }
}

nlohmann::json Metrics::to_json() const {
  return {{"ngan_l2", ngan_l2},
          {"log", log},
          {"cube_root", cube_root},
          {"rel_rmse", rel_rmse},
          {"log_ratio_rms", log_ratio_rms},
          {"log_ratio_floor", log_ratio_floor},
          {"samples", samples}};
}

nlohmann::json AtBound::to_json() const {
  return {{"parameter", parameter}, {"value", value}, {"limit", limit}, {"which", which}};
}

void select_samples_in_place(measured::Table& data, double cutoff_deg) {
  const double c = std::cos(cutoff_deg * core::kPi / 180);
  auto& v = data.samples;
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](const measured::Sample& s) { return !measured::fitted_sample(s, c); }),
          v.end());
  if (v.empty())
    throw std::invalid_argument("no valid samples within the " + std::to_string(cutoff_deg) +
                                " deg cut-off");
  double wsum = 0;  // summed in the samples' order, as select_samples sums them
  for (const auto& s : v) wsum += s.weight;
  for (auto& s : v) s.weight /= wsum;
}

measured::Table select_samples(const measured::Table& data, double cutoff_deg) {
  measured::Table out = data.without_samples();
  out.samples.reserve(data.samples.size());
  core::advise_huge_pages(out.samples.data(), data.samples.size() * sizeof(measured::Sample));
  const double c = std::cos(cutoff_deg * core::kPi / 180);
  double wsum = 0;
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const auto& s = data.samples[i];
    if (!measured::fitted_sample(s, c)) continue;
    out.samples.push_back(s);
    wsum += s.weight;
  }
  if (out.samples.empty())
    throw std::invalid_argument("no valid samples within the " + std::to_string(cutoff_deg) +
                                " deg cut-off");
  for (auto& s : out.samples) s.weight /= wsum;
  return out;
}

namespace {

constexpr double kLum[3] = {0.2126, 0.7152, 0.0722};  // Rec. 709 / sRGB luminance

}  // namespace

double weighted_median(std::vector<std::pair<double, double>>& v, double wsum) {
  // The first y, in (y, w) order, at which the cumulative weight reaches wsum / 2, found by
  // halving the range with nth_element in O(n) rather than by sorting all of it (0.08 s of a
  // MERL fit's 0.1 s floor): everything left of a partition point precedes it in the sorted
  // order too, so the answer is on the side where the cumulative weight is reached.
  const double half = 0.5 * wsum;
  auto lo = v.begin(), hi = v.end();
  double below = 0;  // the weight of everything before lo
  while (hi - lo > 64) {
    const auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi);
    double left = below;
    for (auto it = lo; it <= mid; ++it) left += it->second;
    if (left >= half) {
      hi = mid + 1;
    } else {
      below = left;
      lo = mid + 1;
    }
  }
  std::sort(lo, hi);
  double cum = below, median = lo < hi ? lo->first : 0;
  for (auto it = lo; it < hi; ++it) {
    cum += it->second;
    median = it->first;
    if (cum >= half) break;
  }
  return median;
}

namespace {

// The floor of the RMS log ratio: 1% of the weighted median of the data's luminance (clamped
// at 0); it depends on the data only, so a fit computes it once for all its metrics.
double log_ratio_floor(const measured::Table& sel) {
  std::vector<std::pair<double, double>> v(sel.samples.size());  // (y, weight)
  double wsum = 0, ysum = 0;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const Rgb<double> y = sel.f(j);
    v[j] = {std::max(0.0, y.x * kLum[0] + y.y * kLum[1] + y.z * kLum[2]), sel.samples[j].weight};
    wsum += v[j].second;
    ysum += v[j].first * v[j].second;
  }
  // at least 1e-3 of the mean: a sharp lobe without a diffuse term has its median in a tail of
  // 0 (D below double's range) or 1e-28, where a model value of 1e-33 (kd held at 0) or 1e-6
  // (kd 3.6e-6, which the log1p loss cannot see) counted as a factor of e^616 or 1e22 against a
  // floor of 1% of that median; 1e-3 of the mean is below what a camera or gonioreflectometer
  // resolves
  const double mean = wsum > 0 ? ysum / wsum : 0;
  return std::max({0.01 * weighted_median(v, wsum), 1e-3 * mean, 1e-300});
}

// The metrics of each material on the selected samples, in one pass: the data's transforms are
// computed once for all of them (a fit's metrics and its Lambert baseline's: 0.52 s on a MERL
// table as two passes).
std::vector<Metrics> evaluate_with_floor(const measured::Table& sel,
                                         const std::vector<const Material*>& ms, double lift) {
  constexpr Loss kLosses[3] = {Loss::ngan_l2, Loss::log, Loss::cube_root};
  const std::size_t nm = ms.size();
  const int parts = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // per part and material: the three losses, the relative RMSE's numerator and denominator, the
  // weighted sum of squared log ratios and the weights
  std::vector<std::array<double, 7>> partial(static_cast<std::size_t>(parts) * nm,
                                             {0, 0, 0, 0, 0, 0, 0});
  std::vector<std::vector<MaterialParams<double>>> lobes(nm);
  for (std::size_t k = 0; k < nm; ++k) lobes[k] = lobes_of(*ms[k]);
  // f by the batch evaluator (batch.hpp: eval_material's terms on SIMD lanes, within 1e-12 of
  // it), a tile of samples at a time: eval_material sample by sample was half of this pass
  constexpr std::size_t kTile = 256;
  // The transcendentals (log1p, cbrt, log) a tile at a time, on SIMD lanes where the fitter's
  // are (detail::transform): the data's and each material's, then the sums sample by sample.
  // t[l][c][i]: loss l's transform of channel c of sample i; lg[i]: log(luminance + lift)
  struct Planes {
    double t[3][3][kTile];
    double lg[kTile];
  };
  auto transforms = [&](const double(&v)[3][kTile], const double* lum, std::size_t tn, Planes& p) {
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 3; ++l) detail::transform(LossTransform{kLosses[l]}, v[c], p.t[l][c], tn);
    double shifted[kTile];
    for (std::size_t i = 0; i < tn; ++i) shifted[i] = lum[i] + lift;
    detail::log(shifted, p.lg, tn);
  };
  core::parallel_ranges(
      sel.samples.size(), parts, [&](std::size_t begin, std::size_t end, int part) {
        std::vector<double> dir(6 * kTile), fs(3 * kTile * nm);
        auto span = [&](std::vector<double>& v, std::size_t at, std::size_t n) {
          return std::span<double>(v.data() + at * kTile, n);
        };
        auto data = std::make_unique<Planes>(), model = std::make_unique<Planes>();
        double v[3][kTile], lum[kTile], b[kTile];
        for (std::size_t t0 = begin; t0 < end; t0 += kTile) {
          const std::size_t tn = std::min(kTile, end - t0);
          for (std::size_t i = 0; i < tn; ++i) {
            const auto& s = sel.samples[t0 + i];
            dir[i] = s.wi.x, dir[kTile + i] = s.wi.y, dir[2 * kTile + i] = s.wi.z;
            dir[3 * kTile + i] = s.wo.x, dir[4 * kTile + i] = s.wo.y, dir[5 * kTile + i] = s.wo.z;
            const Rgb<double> y = sel.f(t0 + i);
            for (int c = 0; c < 3; ++c) v[c][i] = y[c] * s.wi.z;
            const double yl = y.x * kLum[0] + y.y * kLum[1] + y.z * kLum[2];
            lum[i] = std::max(0.0, yl);
            b[i] = yl * s.wi.z;
          }
          transforms(v, lum, tn, *data);
          for (std::size_t k = 0; k < nm; ++k) {
            eval_batch(std::span<const MaterialParams<double>>(lobes[k]),
                       {span(dir, 0, tn), span(dir, 1, tn), span(dir, 2, tn)},
                       {span(dir, 3, tn), span(dir, 4, tn), span(dir, 5, tn)},
                       {span(fs, 3 * k, tn), span(fs, 3 * k + 1, tn), span(fs, 3 * k + 2, tn)});
            for (std::size_t i = 0; i < tn; ++i) {
              const double cos_i = sel.samples[t0 + i].wi.z;
              for (int c = 0; c < 3; ++c) v[c][i] = fs[(3 * k + c) * kTile + i] * cos_i;
              lum[i] = fs[3 * k * kTile + i] * kLum[0] + fs[(3 * k + 1) * kTile + i] * kLum[1] +
                       fs[(3 * k + 2) * kTile + i] * kLum[2];
            }
            transforms(v, lum, tn, *model);
            auto& acc = partial[static_cast<std::size_t>(part) * nm + k];
            for (std::size_t i = 0; i < tn; ++i) {
              const double w = sel.samples[t0 + i].weight;
              for (int c = 0; c < 3; ++c)
                for (int l = 0; l < 3; ++l)
                  acc[static_cast<std::size_t>(l)] +=
                      w * core::sqr(model->t[l][c][i] - data->t[l][c][i]);
              const double a = lum[i] * sel.samples[t0 + i].wi.z;
              acc[3] += w * (a - b[i]) * (a - b[i]);
              acc[4] += w * b[i] * b[i];
              const double d = model->lg[i] - data->lg[i];
              acc[5] += w * d * d;
              acc[6] += w;
            }
          }
        }
      });
  std::vector<Metrics> out(nm);
  for (std::size_t k = 0; k < nm; ++k) {
    std::array<double, 7> e{};
    for (int part = 0; part < parts; ++part)
      for (std::size_t q = 0; q < e.size(); ++q)
        e[q] += partial[static_cast<std::size_t>(part) * nm + k][q];
    Metrics& m = out[k];
    m.samples = sel.samples.size();
    m.ngan_l2 = std::sqrt(e[0] / 3);
    m.log = std::sqrt(e[1] / 3);
    m.cube_root = std::sqrt(e[2] / 3);
    m.rel_rmse = e[4] > 0 ? std::sqrt(e[3] / e[4]) : 0;
    m.log_ratio_floor = lift;
    m.log_ratio_rms = e[6] > 0 ? std::sqrt(e[5] / e[6]) : 0;
  }
  return out;
}

Metrics evaluate_with_floor(const measured::Table& sel, const Material& p, double lift) {
  return evaluate_with_floor(sel, std::vector<const Material*>{&p}, lift).front();
}

}  // namespace

Metrics evaluate(const measured::Table& sel, const Material& m) {
  return evaluate_with_floor(sel, m, log_ratio_floor(sel));
}

Metrics evaluate(const measured::Table& sel, const MaterialParams<double>& p) {
  Material m;
  m.params = p;
  return evaluate(sel, m);
}

Material default_template(const std::string& name) {
  Material m;
  if (name == "lambert") {
    m.name = "lambert_fit";
    m.params.model = Model::lambert;
    m.params.kd = Rgb<double>(0.5);
    m.params.ks = Rgb<double>(0);
    return m;
  }
  const bool ggx = name == "ggx";
  if (name == "cook-torrance" || name == "cook_torrance" || ggx) {
    m.name = ggx ? "ggx_fit" : "cook_torrance_fit";
    m.params.model = Model::cook_torrance;
    m.params.distribution = ggx ? Distribution::ggx : Distribution::beckmann;
    m.params.masking = Masking::smith_correlated;
    m.params.fresnel = FresnelType::dielectric;
    m.params.eta = Rgb<double>(1.5);
    m.params.kd = Rgb<double>(0.5);
    m.params.ks = Rgb<double>(0.5);
    m.params.alpha_x = m.params.alpha_y = 0.2;
    return m;
  }
  throw std::invalid_argument("unknown model template \"" + name +
                              "\" (lambert | cook-torrance | ggx | a material JSON file)");
}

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
  const std::size_t nlobes = structure.size();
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
  const std::vector<double> x0 = pack(structure);
  struct GridPoint {
    std::vector<double> alphas;  // per lobe
    std::vector<int> at;         // grid indices per lobe
    double cost;
    std::vector<double> x;
  };
  std::vector<GridPoint> grid;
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
  // 2. LM from the best grid points, at least two grid steps apart (in some lobe's alpha)
  std::vector<std::size_t> order(grid.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return grid[a].cost < grid[b].cost; });
  std::vector<std::size_t> chosen;
  for (std::size_t k : order) {
    if (static_cast<int>(chosen.size()) >= std::max(1, o.starts)) break;
    bool far = true;
    for (std::size_t c : chosen) {
      int d = 0;
      for (std::size_t l = 0; l < grid[k].at.size(); ++l)
        d = std::max(d, std::abs(grid[k].at[l] - grid[c].at[l]));
      far = far && d > 1;
    }
    if (far) chosen.push_back(k);
  }
  FitResult res;
  std::vector<std::vector<int>> start_hold;  // per start: the parameters it held on a bound
  for (std::size_t k : chosen) {
    Solved st =
        solve_bounded(structure, first_data, grid[k].x, o, o.max_iterations, kStartTolerance);
    order_lobes(structure, st.x, &st.hold);
    res.starts.push_back({grid[k].alphas[0], st.cost, st.x, st.iterations, grid[k].alphas});
    start_hold.push_back(st.hold);
    std::string alphas;
    for (double a : grid[k].alphas) alphas += (alphas.empty() ? "" : ", ") + std::to_string(a);
    say("start alpha " + alphas + ": cost " + std::to_string(st.cost) + " after " +
        std::to_string(st.iterations) + " iterations");
  }
  const std::size_t best_k = static_cast<std::size_t>(
      std::min_element(res.starts.begin(), res.starts.end(),
                       [](const StartResult& a, const StartResult& b) { return a.cost < b.cost; }) -
      res.starts.begin());
  const StartResult& best = res.starts[best_k];
  // 3. polish on every selected sample
  const std::vector<Prepared> all = subsampled ? all_async.get() : first_data;
  // The polish starts at the first pass's optimum, a few Gauss-Newton steps from the full-data
  // one.
  Solved pr = solve_bounded(structure, all, best.params, o, o.polish_iterations, kPolishTolerance,
                            &start_hold[best_k]);
  if (pr.termination == "NO_CONVERGENCE") {
    // not an optimum yet (a long, nearly flat valley: brushed aluminium at two light positions
    // took 29): its sigma would be a slope's, not a minimum's. It goes on, for up to 4x more;
    // a fit still not converged says so (FitResult::termination; the CLI warns)
    say("polish: not converged after " + std::to_string(pr.iterations) +
        " iterations; going on for up to " + std::to_string(4 * o.polish_iterations));
    Solved more =
        solve_bounded(structure, all, pr.x, o, 4 * o.polish_iterations, kPolishTolerance, &pr.hold);
    more.iterations += pr.iterations;
    pr = std::move(more);
  }
  const std::vector<double> unordered = pr.x;
  order_lobes(structure, pr.x);
  if (pr.x != unordered || !o.reuse_polish_jtj) pr.jtj.clear();  // swapped lobes: so its slots
  if (std::getenv("BRDFKIT_CERES_REPORT")) say(pr.last.FullReport());
  res.iterations = pr.iterations;
  res.termination = pr.termination;
  say("polish on " + std::to_string(all.size()) + " samples: cost " + std::to_string(pr.cost) +
      ", " + std::to_string(res.iterations) + " iterations, " + res.termination);

  // 4. 1-sigma of the free parameters (sandwich_sigma)
  nlohmann::json sigma;
  if (o.covariance) {
    sigma = sandwich_sigma(structure, all, pr.x, o, pr.jtj.empty() ? nullptr : &pr.jtj);
    res.jtj_from_polish = !pr.jtj.empty();
    say("covariance done");
  }
  res.sigma = sigma;
  res.at_bound = find_at_bound(structure, pr.x, o);
  res.material = unpack_material(templ, pr.x);
  // the Lambert-only baseline, fitted on the first-pass samples, judged on all with the fit
  Material lambert_fit;
  if (!lambert) {
    lambert_fit.params.model = Model::lambert;
    const Structure ls{lambert_fit.params};
    std::vector<double> lx = pack(ls);
    linear_albedos(first, {}, lx);
    const Solved lp = solve_bounded(ls, first_data, lx, o, o.max_iterations, 1e-10);
    lambert_fit = unpack_material(lambert_fit, lp.x);
  }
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
  // A fit the data cannot determine is none of those, however small its residual: fewer
  // samples, or fewer distinct (wi, wo) pairs, than the free parameters that act on one colour
  // channel (a sample gives one equation per channel: kd_r and ks_r are fixed by the red values
  // alone, alpha and a shared eta by every channel), or a singular J^T J (a sigma that is not
  // finite). Distinct pairs are counted only up to that number + 1.
  {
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
    else if (o.covariance && res.sigma.is_object() && res.sigma.contains("error"))
      why = res.sigma["error"].get<std::string>();
    else if (o.covariance)
      for (auto it = res.sigma.begin(); it != res.sigma.end() && why.empty(); ++it)
        if (!it->is_number() || !std::isfinite(it->get<double>()))
          why = "the sigma of " + it.key() + " is not finite (J^T J is singular there)";
    if (!why.empty()) {
      res.quality = "underdetermined";
      res.underdetermined = why;
    }
  }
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
