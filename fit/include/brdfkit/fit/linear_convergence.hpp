// The fitter's detector of linear convergence (solve_bounded in bounded_solve.cpp uses it), in a
// header of its own so that tests/fit/linear_convergence_test.cpp can drive it with made-up paths.
#pragma once

#include <ceres/iteration_callback.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace brdfkit::fit {

// Ends a solve that converges linearly along one direction, with the point that the geometric
// series of its steps leads to. Where the model is far from the data (two lobes of one form on
// a material whose lobes differ), the Gauss-Newton normal matrix overestimates the curvature
// along one direction: every step is the same fraction of the way (the lacquer's polish: each
// step 0.64 of the one before, the actual decrease 1.64 of the model's, 11 iterations of 0.31 s
// on a MERL table). Three successful steps in one direction (cosine > 0.99) that shrink by a
// steady ratio q (within 5%, 0.2 < q < 0.9) end the solve, with the limit of the series, the
// last point + q / (1 - q) times the last step; solve_bounded takes it if its cost is lower.
class LinearConvergence : public ceres::IterationCallback {
 public:
  LinearConvergence(const double* x, int n) : x_(x), n_(n) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration > 0 && !it.step_is_successful) return ceres::SOLVER_CONTINUE;
    path_.emplace_back(x_, x_ + n_);
    const std::size_t k = path_.size();
    if (k < 4) return ceres::SOLVER_CONTINUE;
    double q[2], c[2];
    for (int j = 0; j < 2; ++j) {  // steps k-3 -> k-2 (a), k-2 -> k-1 (b); then one later
      const std::vector<double>&x0 = path_[k - 4 + j], &x1 = path_[k - 3 + j],
            &x2 = path_[k - 2 + j];
      double aa = 0, bb = 0, ab = 0;
      for (int i = 0; i < n_; ++i) {
        const double a = x1[i] - x0[i], b = x2[i] - x1[i];
        aa += a * a, bb += b * b, ab += a * b;
      }
      if (!(aa > 0 && bb > 0)) return ceres::SOLVER_CONTINUE;
      q[j] = std::sqrt(bb / aa);
      c[j] = ab / std::sqrt(aa * bb);
    }
    if (!(c[0] > 0.99 && c[1] > 0.99 && q[1] > 0.2 && q[1] < 0.9 &&
          std::abs(q[1] - q[0]) < 0.05 * q[1]))
      return ceres::SOLVER_CONTINUE;
    const std::vector<double>&x1 = path_[k - 2], &x2 = path_[k - 1];
    limit.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) limit[i] = x2[i] + q[1] / (1 - q[1]) * (x2[i] - x1[i]);
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  std::vector<double> limit;  ///< set when it ended the solve

 private:
  const double* x_;
  int n_;
  std::vector<std::vector<double>> path_;  // the point after each successful step
};

}  // namespace brdfkit::fit
