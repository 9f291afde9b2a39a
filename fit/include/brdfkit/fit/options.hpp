// The fitter's options: the loss, the robust loss and FitOptions (fit.hpp has the fit itself
// and its result). Apart so that the residual code (residual.hpp, shape_lanes.cpp: the longest
// compile of the project, ten minutes under the sanitizers) does not recompile when the result
// struct changes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace brdfkit::fit {

enum class Loss { ngan_l2, log, cube_root };
std::string to_string(Loss l);
Loss loss_from_string(const std::string& s);  ///< throws std::invalid_argument

/// The loss's transform t(v) of a cosine-weighted value v = f cos_i, the one written for the
/// residuals, the data they compare with and the reported metrics, for double or ceres::Jet:
/// v, log(1 + v) or cbrt(v). Measured data may dip below zero: log1p sees at least -0.999999,
/// cbrt at least 1e-36 (cbrt is vertical at 0, where a Jet's derivative would be infinite).
struct LossTransform {
  Loss loss;
  template <class T>
  T operator()(T v) const {
    using std::cbrt;
    using std::log1p;
    switch (loss) {
      case Loss::ngan_l2:
        return v;
      case Loss::log:  // core::max(v, c) is v < c ? c : v, also for Jets and SIMD lanes: NaN stays
        return log1p(core::max(v, T(-0.999999)));
      default:
        return cbrt(core::max(v, T(1e-36)));
    }
  }
  /// dt/dv, for the analytic Jacobian rows (cbrt's floored at v = 1e-12, as a finite slope)
  double derivative(double v) const {
    switch (loss) {
      case Loss::ngan_l2:
        return 1;
      case Loss::log:
        return 1 / (1 + std::max(v, -0.999999));
      default: {
        const double c = std::cbrt(std::max(v, 1e-12));
        return 1 / (3 * c * c);
      }
    }
  }
};

/// A robust loss on every residual, Ceres' rho functions with scale a (> 0), applied to the
/// unweighted loss difference t(f cos) - t(y cos): a is in the loss's units (for `log`, a
/// difference of log(1 + f cos)), independent of the number of samples.
struct Robust {
  enum class Kind { none, huber, cauchy, soft_l1 } kind = Kind::none;
  double scale = 1;
};
Robust robust_from_string(const std::string& s);  ///< "none", "huber:a", "cauchy:a", "soft_l1:a"
std::string to_string(const Robust& r);

inline constexpr double kGridAlphaMin = 0.005, kGridAlphaMax = 1;  ///< the start grid's alpha range

struct FitOptions {
  Loss loss = Loss::log;
  Robust robust;
  double cutoff_deg = 80;  ///< samples with theta_i or theta_o above are not used
  int threads = 0;         ///< 0: all cores
  int alpha_grid = 12;     ///< initialisation grid, log-spaced in [kGridAlphaMin, kGridAlphaMax]
  int starts = 4;          ///< LM starts from the best grid points
  std::size_t first_pass = 20000;  ///< stratified subsample for the starts (0: all samples)
  int max_iterations = 50;         ///< per start, on the first-pass samples
  int polish_iterations = 25;      ///< on all samples; not converged: up to 4x more
  bool covariance = true;
  /// The covariance takes J^T J from the polish's last evaluation where that was at the
  /// optimum (one pass over the samples fewer); false: it computes J^T J anew (tests compare)
  bool reuse_polish_jtj = true;
  std::uint64_t seed = 1;
  std::size_t block_size = 1024;                     ///< samples per Ceres residual block
  std::function<void(const std::string&)> progress;  ///< stage messages (may be empty)
};

}  // namespace brdfkit::fit
