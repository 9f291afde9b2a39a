// The property-check suite: every check returns its measured value, the value's own
// uncertainty (Monte Carlo sigma or quadrature error estimate) and the threshold derived from
// that uncertainty plus a stated floor. Each check rejects a deliberately broken model in the
// tests (tests/montecarlo/checks_test.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/montecarlo/estimate.hpp"

namespace brdfkit::montecarlo {

struct CheckResult {
  std::string name;
  bool passed = false;
  /// false when the BRDF itself declares that the property does not hold (an anisotropic
  /// material is not isotropic): the check must then fail, and passing would be the error.
  bool expected_pass = true;
  bool skipped = false;  ///< not applicable (e.g. no microfacet distribution)
  /// A check with an uncertainty decides from its interval: pass when the whole interval is on
  /// the right side of its bound, fail when the whole interval is on the wrong side, and
  /// inconclusive only when the interval still straddles the bound at the check's resolution or
  /// budget. Counts as not ok (exit 1), never as a pass.
  bool inconclusive = false;
  double value = 0;
  double std_error = 0;  ///< uncertainty of value (0 for exact, deterministic checks)
  double threshold = 0;
  std::string rule;  ///< how value and threshold decide, e.g. "value <= threshold"
  /// Which side of threshold passes: value <= threshold, |value - 1| <= threshold, or
  /// value >= threshold.
  enum class Bound { at_most, near_one, at_least };
  Bound bound = Bound::at_most;
  /// The criterion in a few symbols, as the check's table row states it: "<= 1e-10",
  /// "|x - 1| + 3 sigma <= 1e-06", "p >= 0.00334451", "E + 5.34 sigma <= 1.000001", "count = 0".
  std::string criterion;
  /// The sigmas the criterion keeps between value and bound: 3 for the quadrature checks, the
  /// energy check's k; 0 where it keeps none.
  double k_sigma = 0;
  std::string detail;       ///< what was measured, where the worst case was
  std::size_t samples = 0;  ///< Monte Carlo samples spent (energy; 0 for the others)
  double seconds = 0;
  /// The result agrees with what the BRDF declares.
  bool ok() const { return skipped || (!inconclusive && passed == expected_pass); }
  /// "pass", "FAIL", "inconclusive" or "skipped".
  std::string state() const;
  /// How far value lies inside its criterion, in units of std_error: its distance from the bound
  /// less the k_sigma the criterion keeps (negative: the criterion is not met). NaN for an exact
  /// check (std_error 0).
  double margin_sigma() const;
};

/// 0 deg, then 0.5, 1.5, ..., 89.5 deg: the white furnace's default theta_o.
std::vector<double> furnace_grid();

struct CheckOptions {
  /// Called with each check's name before it runs (run_checks; `brdfkit check`'s progress
  /// line); empty: nothing is called.
  std::function<void(const std::string& check)> on_check;
  std::uint64_t seed = 1;
  /// chi-square samples per incident direction, and the number of random pairs for the
  /// reciprocity, isotropy and finiteness checks.
  std::size_t samples = 1 << 17;
  /// The energy check's resolution: it decides from each estimate's interval and stops
  /// sampling an angle as soon as that is decided, or when its sigma reaches
  /// 3 albedo_sigma / (k + t_power) (k the decision quantile): an excess of 3 x albedo_sigma
  /// over 1 is then caught with probability >= power, and a material at 1 - 3 x albedo_sigma
  /// passes with at least that probability; nearer the bound it may end inconclusive.
  double albedo_sigma = 1e-4;
  double power = 0.99;
  /// Samples per replicate the energy check may spend on one incidence angle (16 replicates);
  /// an estimate that has not reached its sigma by then makes the check inconclusive.
  std::size_t energy_budget = std::size_t{1} << 20;
  double significance = 0.01;  ///< family-wise false-alarm rate of each statistical check
  /// Relative asymmetry allowed by reciprocity. brdfkit's own terms are symmetric bit for bit
  /// (measured asymmetry 0); a BRDF that computes wi.h and wo.h separately differs by rounding,
  /// up to ~1e-11 relative near grazing. 1e-10 allows that and is still 9 decades below the
  /// asymmetry of any non-reciprocal model (the notes' Schlick: ~0.9).
  double reciprocity_tolerance = 1e-10;
  /// Relative change allowed under a rotation about n: the rotation moves each direction by a
  /// few ulp, which moves f by < 2e-11 relative for alpha >= 1e-4 (d ln D / d theta < 2e5).
  double isotropy_tolerance = 1e-8;
  /// eval() and the general composition compute h, wi.h, D and G by different formulas; per
  /// pair they may differ by composition_ops x eps x (1 + kappa), kappa the pair's measured
  /// condition number (relative change of f per relative change of the inputs).
  double composition_ops = 16;
  std::vector<double> energy_theta_deg{0, 15, 30, 45, 60, 70, 80, 85, 89};
  std::vector<double> chi2_theta_deg{20, 60, 85};
  /// The white furnace's theta_o: 0 and 0.5, 1.5, ..., 89.5 (furnace_grid, 91 angles), so
  /// that every theta in [0, 90] is within 0.5 deg of one: a defect of G1 (or of Lambda)
  /// whose full width at half maximum is 1 deg or more is seen at half its height or more.
  /// phi_o steps by the golden angle from 0.4 rad, which an anisotropic D sees.
  std::vector<double> furnace_theta_deg = furnace_grid();
  std::vector<std::string> skip;  ///< names of checks not to run
};

/// One point of an energy curve: the reflected energy for light from theta, per channel.
struct EnergyPoint {
  double theta_deg = 0;
  RgbEstimate energy;
};

struct CheckReport {
  std::string brdf;
  std::vector<CheckResult> checks;
  std::vector<EnergyPoint> energy_curve;
  double seconds = 0;
  bool ok() const;
};

CheckResult check_reciprocity(const Brdf& f, const CheckOptions& o);
CheckResult check_energy(const Brdf& f, const CheckOptions& o,
                         std::vector<EnergyPoint>* curve = nullptr);
CheckResult check_isotropy(const Brdf& f, const CheckOptions& o);
/// eval() against MicrofacetView::composed() on random pairs (skipped without a composition).
CheckResult check_composition(const Brdf& f, const CheckOptions& o);
/// For anisotropic BRDFs: invariance under phi -> phi + pi and under y -> -y (exact maps).
CheckResult check_anisotropic_symmetry(const Brdf& f, const CheckOptions& o);
CheckResult check_d_normalization(const Brdf& f, const CheckOptions& o);
CheckResult check_white_furnace(const Brdf& f, const CheckOptions& o);
/// chi-square of sample() against pdf() (first) and per-sample weight consistency (second).
std::pair<CheckResult, CheckResult> check_sampling(const Brdf& f, const CheckOptions& o);
CheckResult check_finite_nonnegative(const Brdf& f, const CheckOptions& o);

/// Adaptive estimates: Owen-Sobol points, BRDF sampling, 16 replicates, the samples per
/// replicate grown from 4096 until every channel's sigma is at most `sigma` or `budget`
/// samples per replicate are spent (check the returned sigma: it may be above `sigma`).
/// Energy reflected for light from wi (integral f(wi, wo) cos_o dwo):
RgbEstimate adaptive_energy(const Brdf& f, const Vec3<double>& wi, double sigma, std::uint64_t seed,
                            std::size_t budget = std::size_t{1} << 20);
/// Directional albedo seen from wo (integral f(wi, wo) cos_i dwi):
RgbEstimate adaptive_albedo(const Brdf& f, const Vec3<double>& wo, double sigma, std::uint64_t seed,
                            std::size_t budget = std::size_t{1} << 20);

/// The sigma at which the energy check stops refining an undecided estimate, so that it has the
/// power stated in CheckOptions (3 albedo_sigma / (k + t_power)); k is energy_quantile().
double energy_sigma_required(const CheckOptions& o);
/// The energy check's one-sided decision quantile k: Student's t (15 dof) at
/// 1 - alpha_a / (3 looks), alpha_a the Sidak share of `significance` of one incidence angle.
double energy_quantile(const CheckOptions& o);
/// How many sample counts the energy check's sequential rule may look at per angle: the powers
/// of 2 from min(4096, energy_budget) to energy_budget.
int energy_looks(const CheckOptions& o);

/// max over channels of |a - b| / max(|a|, |b|, 1e-3): relative, absolute below 1e-3 sr^-1
/// (differences between values that are both ~0, 1e-27 against 0 deep in a lobe's tail, say
/// nothing about the property tested). The reciprocity and isotropy checks' measure, for
/// analytic BRDFs and measured tables alike.
double relative_difference(const Rgb<double>& a, const Rgb<double>& b);

/// The whole suite, in a fixed order.
CheckReport run_checks(const Brdf& f, const CheckOptions& o);

/// Names of all checks, in run order.
std::vector<std::string> check_names();

}  // namespace brdfkit::montecarlo
