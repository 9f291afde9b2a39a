// The fit's solver (bounded_solve.hpp): Ceres' Levenberg-Marquardt on the fit's residual blocks,
// with an active set of bounds.
#include "bounded_solve.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "brdfkit/fit/linear_convergence.hpp"
#include "brdfkit/fit/residual.hpp"

namespace brdfkit::fit::detail {

bool on_bound(double v, double b, double lo, double hi) {
  return std::abs(v - b) <= std::max(1e-3 * std::abs(b), 1e-6 * (hi - lo));
}

namespace {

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

}  // namespace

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
                     double tolerance, const std::vector<int>* hold0) {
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

}  // namespace brdfkit::fit::detail
