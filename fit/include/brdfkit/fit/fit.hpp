// Fitting analytic materials to tabulated data with Ceres (Levenberg-Marquardt, bounds on every
// parameter, residuals in blocks of many samples, DENSE_NORMAL_CHOLESKY, all cores).
//
// A template may have two specular lobes (Material::lobes): each lobe has its own ks, alpha and
// Fresnel slots (layout.hpp), the material one kd, and f_c = kd_c / pi + sum_l ks_lc S_lc.
//
// The fitted model keeps the template's structure (model, distribution, masking, Fresnel type,
// denominator). Free parameters: kd and ks per channel; log alpha (log alpha_x and log alpha_y if
// the template is anisotropic); the Fresnel parameters (dielectric eta, conductor eta and k,
// Schlick f0), each per channel where the template gives it as [r, g, b], else one value shared
// by the channels (layout.hpp). f_c = kd_c / pi + ks_c S_c(alpha, F_c), which the residual
// exploits: D G is computed once per sample, F once (shared) or per channel.
//
// Losses (every fit reports all of them; w = the sample's solid-angle measure, normalised):
//   ngan-l2:   sqrt(w) (f cos_i - y cos_i)                        (Ngan et al. 2005)
//   log:       sqrt(w) (log(1 + f cos_i) - log(1 + y cos_i))      (Loew et al. 2012, E2)
//   cube-root: sqrt(w) (cbrt(f cos_i) - cbrt(y cos_i))            (Fores et al. 2012)
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/fit/layout.hpp"
#include "brdfkit/fit/options.hpp"
#include "brdfkit/measured/table.hpp"

namespace brdfkit::fit {

/// All error metrics of a material against data (same samples, same weights).
struct Metrics {
  double ngan_l2 = 0, log = 0, cube_root = 0;
  /// Weighted RMS of (f - y) cos_i over the weighted RMS of y cos_i, on luminance (a colour
  /// outside the fit's gamut does not count as a model error).
  double rel_rmse = 0;
  /// The quality grade's metric, which weighs the whole lobe: the solid-angle-weighted RMS of
  /// log((f + e) / (y + e)) on luminance, so every sample counts as a relative error whatever
  /// its size (a specular peak 1e3 above the diffuse level counts no more than a diffuse sample).
  /// e = log_ratio_floor = 1% of the weighted median of y, but at least 1e-3 of its weighted
  /// mean (a sharp lobe's median lies in a tail of 0 or 1e-28): data at the noise floor count
  /// as differences of that size, not as infinite ratios.
  double log_ratio_rms = 0;
  double log_ratio_floor = 0;
  std::size_t samples = 0;
  nlohmann::json to_json() const;
};

struct StartResult {
  double alpha0 = 0;           ///< grid alpha it started from (the first lobe's)
  double cost = 0;             ///< final loss on the first-pass samples
  std::vector<double> params;  ///< the parameter vector (layout.hpp; kParams per lobe)
  int iterations = 0;
  std::vector<double> alpha0_lobes;  ///< every lobe's grid alpha
};

/// How far a free parameter's sigma holds (sigma_drift(), residual.hpp): the most its sigma
/// changes, as a factor >= 1, where J^T J is formed again t sigma either way along the
/// linearised profile of any free parameter (its own, or one the valley couples it to).
struct SigmaDrift {
  std::string parameter;  ///< a parameter_name() entry
  int slot = 0;           ///< its slot (layout.hpp)
  double factor = 1;      ///< max(s1 / s0, s0 / s1) over the ends; infinite: singular there
  double at_sigmas = 2;   ///< t
  int along_slot = 0;     ///< the parameter whose profile's end gave `factor`
};

/// A free parameter that ended at, or next to, a limit of the search: the data may want a value
/// beyond it, and its sigma is no Gaussian 1-sigma there.
struct AtBound {
  std::string parameter;  ///< a parameter_name() entry
  int slot = 0;           ///< its slot (layout.hpp)
  double value = 0;       ///< in the parameter's own units, alpha itself for log_alpha_*
  double limit = 0;       ///< the limit, in the same units
  /// "lower" or "upper" bound (within max(1e-3 |bound|, 1e-6 of the range)), or
  /// "grid floor": alpha below the start grid's second point (one grid step above its 0.005)
  std::string which;
  nlohmann::json to_json() const;
};

struct FitResult {
  Material material;
  Metrics metrics;
  std::vector<StartResult> starts;
  nlohmann::json sigma;           ///< 1-sigma per free parameter (sandwich covariance, see fit.cpp)
  bool jtj_from_polish = false;   ///< sigma's J^T J came from the polish (FitOptions)
  std::vector<AtBound> at_bound;  ///< free parameters at a limit (empty: none)
  /// per free parameter with a finite sigma and not at a bound: how far its sigma holds. Above
  /// kSigmaDriftLimit that sigma is no error bar: the cost's valley bends or widens within
  /// kSigmaDriftAt sigma (a conductor's eta and k per channel seen over a few theta_d, where
  /// the data fix ks F, not eta and k; tests/render/closed_loop_test.cpp). The grade is the
  /// metric's still (the material's values are fixed by the data); the CLI warns.
  std::vector<SigmaDrift> sigma_drift;
  static constexpr double kSigmaDriftAt = 2, kSigmaDriftLimit = 3;
  int iterations = 0;  ///< of the final polish
  double seconds = 0;
  std::string termination;
  /// "good" (metrics.log_ratio_rms < 0.15: fit and data differ by a typical factor below
  /// exp(0.15) = 1.16), "fair" (< 0.5, a factor 1.65) or "poor": the model cannot explain the
  /// data. Graded on log_ratio_rms, not rel_rmse, which a few specular-peak samples can carry.
  /// ... or "underdetermined", whatever the metric: fewer fitted samples, or fewer distinct
  /// (wi, wo) pairs, than unknowns_per_channel, or a singular J^T J (no finite sigma); then
  /// `underdetermined` says which, with both counts.
  std::string quality;
  std::string underdetermined;
  int free_parameters = 0;
  /// The free parameters that act on one colour channel, the most over the channels: kd and ks
  /// of that channel (and its Fresnel parameters when they are per channel), plus the shared
  /// ones (alpha, a shared eta). Each sample gives one equation per channel.
  int unknowns_per_channel = 0;
  std::size_t fitted_samples = 0;
  std::size_t distinct_directions = 0;  ///< counted up to free_parameters + 1
  static constexpr const char* kQualityMetric = "log_ratio_rms";
  static constexpr double kGoodBelow = 0.15, kFairBelow = 0.5;
  /// For Cook-Torrance templates: a Lambert-only fit with the same loss on the same samples,
  /// and the ratio of the two fits' values of the chosen loss (< 1: Cook-Torrance is better).
  Metrics lambert;
  double gain_over_lambert = 0;
};

/// The samples a fit uses: valid, within the cut-off; their weights normalised to sum 1.
measured::Table select_samples(const measured::Table& data, double cutoff_deg);
/// select_samples without a copy: data keeps those samples, in their order, with the same
/// weights to the bit (the CLI's MERL path: a copy is ~100 MB of fresh memory).
void select_samples_in_place(measured::Table& data, double cutoff_deg);

/// The weighted median of (y, w) pairs: the first y, in ascending (y, w) order, at which the
/// cumulative weight reaches wsum / 2 (the last y if rounding keeps it below; 0 if empty), as a
/// full sort and scan would find it, in O(n). Reorders v. (Metrics::log_ratio_floor's median.)
double weighted_median(std::vector<std::pair<double, double>>& v, double wsum);

Metrics evaluate(const measured::Table& selected, const MaterialParams<double>& p);
Metrics evaluate(const measured::Table& selected, const Material& m);

/// The sentence that names every parameter of `drift` whose sigma is no error bar (factor above
/// FitResult::kSigmaDriftLimit), as the summary names them (slot_label()), with its factor;
/// empty if none (the CLI's warning).
std::string describe_drift(const Structure& structure, const std::vector<SigmaDrift>& drift);

/// Fits templ's structure (one diffuse term and 1 to kMaxFitLobes specular lobes) to data.
/// With two lobes the start grid runs over pairs of alphas (alpha increasing when the lobes
/// differ only in alpha and ks, which the result keeps: the sharper lobe first), kd and both
/// ks solved linearly at each pair.
FitResult fit(const measured::Table& data, const Material& templ, const FitOptions& o);
/// fit() on a table select_samples (or select_samples_in_place) made with o.cutoff_deg, used as
/// it is (no copy): the same result as fit() on the table it was selected from. Throws
/// std::invalid_argument on a sample select_samples would not keep.
FitResult fit_selected(const measured::Table& selected, const Material& templ, const FitOptions& o);

/// The documented default templates: "lambert", "cook-torrance" (Beckmann, height-correlated
/// Smith, exact dielectric Fresnel, denominator 4, kd 0.5, ks 0.5, alpha 0.2, eta 1.5) and
/// "ggx" (the same with the GGX distribution).
Material default_template(const std::string& name);  ///< throws std::invalid_argument

}  // namespace brdfkit::fit
