// The fit's solver: Levenberg-Marquardt (Ceres) with an active set of bounds, on the residual
// blocks of residual.hpp (bounded_solve.cpp says how and why).
#pragma once

#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"

namespace brdfkit::fit::detail {

/// Whether v sits on bound b of a parameter whose range is [lo, hi]: within max(1e-3 |b|, 1e-6
/// of the range).
bool on_bound(double v, double b, double lo, double hi);

/// A solve's result.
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

/// Minimises the loss of structure s on data from x0, within the parameters' bounds, in at most
/// max_iterations LM iterations over all its rounds; tolerance: the relative cost change that
/// ends a round. hold0: the parameters to hold on their bounds from the start (nullptr: those
/// the gradient at x0 pushes outward).
Solved solve_bounded(const Structure& s, const std::vector<Prepared>& data,
                     const std::vector<double>& x0, const FitOptions& o, int max_iterations,
                     double tolerance, const std::vector<int>* hold0 = nullptr);

}  // namespace brdfkit::fit::detail
