#include "brdfkit/montecarlo/checks.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include "brdfkit/core/format.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/montecarlo/chi2.hpp"
#include "brdfkit/montecarlo/integrate.hpp"
#include "brdfkit/montecarlo/quadrature.hpp"
#include "brdfkit/montecarlo/random.hpp"
#include "brdfkit/montecarlo/special.hpp"

namespace brdfkit::montecarlo {

double relative_difference(const Rgb<double>& a, const Rgb<double>& b) {
  double m = 0;
  for (int c = 0; c < 3; ++c) {
    const double s = std::max({std::abs(a[c]), std::abs(b[c]), 1e-3});
    m = std::max(m, std::abs(a[c] - b[c]) / s);
  }
  return m;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string num(double v, int significant = 4) {
  return core::format_number(v, significant);
}

double deg(double d) {
  return d * core::kPi / 180;
}

// A random direction on the hemisphere; a fifth of them grazing, cos in [1e-6, 0.05].
Vec3<double> random_direction(Pcg32& rng) {
  const double u = rng.next_double();
  double z;
  if (u < 0.2)
    z = std::exp(std::log(1e-6) + (std::log(0.05) - std::log(1e-6)) * rng.next_double());
  else
    z = rng.next_double();
  z = std::max(z, 1e-6);
  const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * core::kPi * rng.next_double();
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Largest relative difference between f on random pairs and f on the transformed pairs.
template <class Map>
std::pair<double, std::string> max_pair_difference(std::size_t n, std::uint64_t seed, Map&& map) {
  Pcg32 rng(derive_seed(seed, 11));
  double worst = 0;
  std::string where;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<double> wi = random_direction(rng), wo = random_direction(rng);
    const auto [a, b] = map(wi, wo, rng);
    const double d = relative_difference(a, b);
    if (d > worst || std::isnan(d)) {
      worst = std::isnan(d) ? INFINITY : d;
      std::ostringstream s;
      s.precision(6);
      s << "worst at wi=(" << wi.x << "," << wi.y << "," << wi.z << ") wo=(" << wo.x << "," << wo.y
        << "," << wo.z << "): " << a.x << " vs " << b.x;
      where = s.str();
    }
  }
  return {worst, where};
}

// value +- err against the band target +- tolerance: +1 the interval is inside (pass), -1 it is
// wholly outside or not finite (fail), 0 it straddles an edge.
int band_state(double value, double target, double err, double tolerance) {
  const double dev = std::abs(value - target);
  if (!(std::isfinite(dev) && std::isfinite(err))) return -1;
  if (dev + err <= tolerance) return 1;
  return dev - err > tolerance ? -1 : 0;
}

// A quadrature check of an equality, decided by band_state against r.threshold.
void decide_band(CheckResult& r, double target, double err) {
  const int state = band_state(r.value, target, err, r.threshold);
  r.passed = state > 0;
  r.inconclusive = state == 0;
}

// A quadrature of an integral that should be 1, refined (panels split in 2, 4, 8) until its
// interval value +- 3 x error is decided against the band 1 +- tolerance, or at the finest level.
RgbEstimate refined_quadrature(const std::function<RgbEstimate(int level)>& rule,
                               double tolerance) {
  RgbEstimate e;
  for (int level = 0;; ++level) {
    e = rule(level);
    const int state = band_state(e.value.x, 1, 3 * e.std_error.x, tolerance);
    // a failure is confirmed at the next level (the error estimate, fine against coarse rule,
    // can understate the fine rule's error where the integrand has a kink between nodes)
    if (state > 0 || (state < 0 && level >= 1) || level == 3) return e;
  }
}

}  // namespace

std::vector<double> furnace_grid() {
  std::vector<double> t{0};
  for (int k = 0; k < 90; ++k) t.push_back(k + 0.5);
  return t;
}

std::string CheckResult::state() const {
  if (skipped) return "skipped";
  if (inconclusive) return "inconclusive";
  return passed ? "pass" : "FAIL";
}

double CheckResult::margin_sigma() const {
  if (!(std_error > 0)) return std::numeric_limits<double>::quiet_NaN();
  switch (bound) {
    case Bound::near_one:
      return (threshold - std::abs(value - 1)) / std_error - k_sigma;
    case Bound::at_least:
      return (value - threshold) / std_error - k_sigma;
    default:
      return (threshold - value) / std_error - k_sigma;
  }
}

bool CheckReport::ok() const {
  return std::all_of(checks.begin(), checks.end(), [](const CheckResult& c) { return c.ok(); });
}

std::vector<std::string> check_names() {
  return {"finite_nonnegative", "reciprocity",   "composition", "isotropy", "anisotropic_symmetry",
          "d_normalization",    "white_furnace", "energy",      "chi2",     "sample_weights"};
}

namespace {

// One check's frame: a result named `name`, what body writes into it, and its wall time.
template <class Body>
CheckResult timed_check(const char* name, Body&& body) {
  const auto t0 = Clock::now();
  CheckResult r;
  r.name = name;
  body(r);
  r.seconds = seconds_since(t0);
  return r;
}

// The decision of a check whose value is the worst case of an exact measure: pass when it is at
// most the threshold.
void decide_at_most(CheckResult& r, double worst, double threshold, std::string rule) {
  r.value = worst;
  r.threshold = threshold;
  r.rule = std::move(rule);
  r.criterion = "<= " + num(threshold, 6);
  r.passed = worst <= threshold;
}

}  // namespace

CheckResult check_reciprocity(const Brdf& f, const CheckOptions& o) {
  return timed_check("reciprocity", [&](CheckResult& r) {
    const auto [worst, where] = max_pair_difference(
        o.samples, o.seed, [&](const Vec3<double>& wi, const Vec3<double>& wo, Pcg32&) {
          return std::pair{f.eval(wi, wo), f.eval(wo, wi)};
        });
    decide_at_most(r, worst, o.reciprocity_tolerance,
                   "max relative |f(wi,wo) - f(wo,wi)| (absolute below 1e-3) <= threshold");
    r.detail = std::to_string(o.samples) + " random pairs, 20% grazing (cos in [1e-6, 0.05])";
    if (!r.passed) r.detail += "; " + where;
  });
}

CheckResult check_composition(const Brdf& f, const CheckOptions& o) {
  return timed_check("composition", [&](CheckResult& r) {
    if (!has_composition(f)) {
      r.skipped = true;
      r.detail = f.microfacet() ? "the BRDF provides no general composition"
                                : "not a microfacet model, nor a sum of microfacet lobes";
      return;
    }
    Pcg32 rng(derive_seed(o.seed, 13));
    // Per pair, the tolerance is C eps (1 + kappa): kappa is the pair's componentwise condition
    // number (a dot product near cos_d = 0, D's exponent and 1/G1 near grazing all show up in
    // it) plus |ln f|. Two correct paths differ by rounding of that order; C = o.composition_ops
    // bounds the rounding steps.
    const double eps = std::numeric_limits<double>::epsilon();
    double worst = 0;
    std::string where;
    for (std::size_t i = 0; i < o.samples; ++i) {
      const Vec3<double> wi = random_direction(rng), wo = random_direction(rng);
      const Rgb<double> a = f.eval(wi, wo), b = f.composition(wi, wo);
      double d = 0;
      for (int c = 0; c < 3; ++c) {
        // relative, absolute only below 1e-200 sr^-1 (a value that is 0 in one path and an
        // underflowed tail in the other)
        const double s = std::max({std::abs(a[c]), std::abs(b[c]), 1e-200});
        d = std::max(d, std::isnan(a[c] - b[c]) ? INFINITY : std::abs(a[c] - b[c]) / s);
      }
      // kappa >= 0 can only lower the ratio: compute it only where the ratio without it
      // would be a new worst
      const double bound = d / (o.composition_ops * eps);
      if (!(bound > worst) && !std::isnan(d)) continue;
      const double kappa = composition_condition(f, wi, wo);
      const double ratio = bound / (1 + kappa);
      if (ratio > worst || std::isnan(ratio)) {
        worst = std::isnan(ratio) ? INFINITY : ratio;
        std::ostringstream s;
        s.precision(6);
        s << "worst at wi=(" << wi.x << "," << wi.y << "," << wi.z << ") wo=(" << wo.x << ","
          << wo.y << "," << wo.z << "): eval " << a.x << " vs composed " << b.x
          << ", relative difference " << d << ", kappa " << kappa;
        where = s.str();
      }
    }
    r.value = worst;
    r.threshold = 1;
    r.rule = "max over pairs of relative |eval(wi,wo) - f composed from d(), g1() and F| / (" +
             num(o.composition_ops, 3) +
             " eps (1 + kappa)) <= 1, kappa the pair's componentwise condition number + |ln f|";
    r.criterion = "<= 1";
    r.passed = worst <= r.threshold;
    r.detail = std::to_string(o.samples) +
               " random pairs, 20% grazing: eval() (and its fused fast path) against the general "
               "composition " +
               (f.microfacet() ? std::string("whose d() and g1() the d_normalization and "
                                             "white_furnace checks integrate")
                               : std::string("summed over the lobes (the d_normalization and "
                                             "white_furnace checks are of one lobe and skip this "
                                             "BRDF)"));
    r.detail += "; " + where;
  });
}

CheckResult check_isotropy(const Brdf& f, const CheckOptions& o) {
  return timed_check("isotropy", [&](CheckResult& r) {
    r.expected_pass = f.claims_isotropy();
    const auto [worst, where] = max_pair_difference(
        o.samples, o.seed + 1, [&](const Vec3<double>& wi, const Vec3<double>& wo, Pcg32& rng) {
          const double phi = 2 * core::kPi * rng.next_double();
          return std::pair{f.eval(wi, wo),
                           f.eval(rotate_about_normal(wi, phi), rotate_about_normal(wo, phi))};
        });
    decide_at_most(r, worst, o.isotropy_tolerance,
                   "max relative change of f under a common rotation about n (absolute below 1e-3) "
                   "<= threshold");
    r.detail = std::to_string(o.samples) + " random pairs and rotations";
    if (!r.expected_pass) r.detail += "; the BRDF declares itself anisotropic, so this must fail";
    if (!r.passed) r.detail += "; " + where;
  });
}

CheckResult check_anisotropic_symmetry(const Brdf& f, const CheckOptions& o) {
  return timed_check("anisotropic_symmetry", [&](CheckResult& r) {
    if (f.claims_isotropy()) {
      r.skipped = true;
      r.detail = "isotropic BRDF (covered by the isotropy check)";
      return;
    }
    const auto [worst, where] = max_pair_difference(
        o.samples, o.seed + 2, [&](const Vec3<double>& wi, const Vec3<double>& wo, Pcg32& rng) {
          // Both maps are exact in floating point: (x, y) -> (-x, -y) and (x, y) -> (x, -y).
          const bool half_turn = rng.next_double() < 0.5;
          auto m = [&](const Vec3<double>& w) {
            return half_turn ? Vec3<double>(-w.x, -w.y, w.z) : Vec3<double>(w.x, -w.y, w.z);
          };
          return std::pair{f.eval(wi, wo), f.eval(m(wi), m(wo))};
        });
    decide_at_most(r, worst, o.reciprocity_tolerance,
                   "max relative change under phi -> phi + pi and y -> -y <= threshold");
    r.detail = std::to_string(o.samples) + " random pairs";
    if (!r.passed) r.detail += "; " + where;
  });
}

namespace {

// The sigma an estimate must reach next, from the estimate so far; negative once no more
// sampling is wanted.
using SigmaWanted = std::function<double(const RgbEstimate&)>;

// The sample counts per replicate adaptive() looks at: powers of 2 from min(4096, budget) up to
// the budget (rounded down to a power of 2). Their number bounds the looks of the energy
// check's sequential rule.
std::size_t first_look(std::size_t budget) {
  return std::min<std::size_t>(4096, std::bit_floor(std::max<std::size_t>(budget, 1)));
}
int looks(std::size_t budget) {
  const std::size_t last = std::bit_floor(std::max<std::size_t>(budget, 1));
  return std::countr_zero(last) - std::countr_zero(first_look(budget)) + 1;
}

RgbEstimate adaptive(const Brdf& f, const Vec3<double>& w, const SigmaWanted& wanted,
                     std::uint64_t seed, bool albedo, std::size_t budget) {
  IntegratorOptions io;
  io.points = PointSet::sobol_owen;
  io.mapping = Mapping::brdf;
  io.replicates = 16;
  // At least 16 x 4096 evaluations: with fewer, a rare feature of the integrand (samples that
  // fall below the horizon, a thin lobe) can be missed by all 16 replicates alike, and their
  // spread then understates the error (measured: 5 sigma deviations at 16 x 256).
  budget = std::bit_floor(std::max<std::size_t>(budget, 1));  // replicates stay nets
  io.samples = first_look(budget);
  io.seed = seed;
  RgbEstimate e;
  for (;;) {
    // the estimate at N samples is a function of (seed, N) alone: the same points and
    // scrambles whatever path led to N (what the sequential rule's proof needs)
    e = albedo ? directional_albedo(f, w, io) : reflected_energy(f, w, io);
    const double s = std::max({e.std_error.x, e.std_error.y, e.std_error.z});
    const double sigma = wanted(e);
    if (sigma < 0 || !(s > sigma) || io.samples >= budget) break;
    // Owen-scrambled nets on importance-sampled lobes converge about as N^-0.75
    // (performance.md §1.2): grow N for the target at that rate, at most 16x a step, then round
    // up to a power of 2 so every replicate stays a net.
    const double grow = std::min(16.0, std::max(2.0, 1.1 * std::pow(s / sigma, 1 / 0.75)));
    std::size_t next = io.samples;
    while (next < io.samples * grow && next < budget) next *= 2;
    io.samples = next;
  }
  return e;
}

}  // namespace

RgbEstimate adaptive_energy(const Brdf& f, const Vec3<double>& wi, double sigma, std::uint64_t seed,
                            std::size_t budget) {
  return adaptive(
      f, wi, [sigma](const RgbEstimate&) { return sigma; }, seed, false, budget);
}

RgbEstimate adaptive_albedo(const Brdf& f, const Vec3<double>& wo, double sigma, std::uint64_t seed,
                            std::size_t budget) {
  return adaptive(
      f, wo, [sigma](const RgbEstimate&) { return sigma; }, seed, true, budget);
}

int energy_looks(const CheckOptions& o) {
  return looks(o.energy_budget);
}

// The energy check's decision quantile, one-sided Student's t (16 replicates, 15 dof): Sidak
// over the incidence angles (independent estimates, each from its own seed), then a union bound
// over the 3 channels of an angle (one set of samples) and over the looks the sequential rule
// may take at that angle.
double energy_quantile(const CheckOptions& o) {
  const int angles = std::max<int>(1, static_cast<int>(o.energy_theta_deg.size()));
  const double per_angle = sidak(o.significance, angles);
  return student_t_quantile(1 - per_angle / (3.0 * looks(o.energy_budget)), 15);
}

// An estimate of E = 1 + 3 s_target must have its lower bound E_hat - k s above 1 with
// probability >= power: with (E_hat - E) / s ~ t_15, that holds when s (k + t_power) <= 3 s_target
// (and the same for E = 1 - 3 s_target and the upper bound).
double energy_sigma_required(const CheckOptions& o) {
  return 3 * o.albedo_sigma / (energy_quantile(o) + student_t_quantile(o.power, 15));
}

// The sequential rule. At each angle the estimate grows (16 replicates of N = 4096, 8192, ...
// samples, N at most the budget) and after each look every channel's one-sided interval
// [E - k s, E + k s] is set against the bound B = 1 + 1e-6: below it whole, the channel passes;
// above it whole, it fails; else it is open. Sampling at an angle stops at the first look where
// a channel fails or none is open, or where s has reached energy_sigma_required (the resolution
// S = albedo_sigma: |E - B| >= 3 S is then decided with probability >= power), or at the budget.
// Error rate: the estimate at N is a function of (seed, N) alone, so a wrong decision at an
// angle implies that the interval at one of the `looks` possible N (whatever path was taken)
// misses E on the side that matters. Each misses with probability <= alpha_a / (3 looks), so
// the angle errs with probability <= alpha_a = 1 - (1 - significance)^(1/angles) (union bound
// over channels and looks), and the check errs with probability <= significance over its
// independent angles. The t-intervals themselves rest on the replicate means being normal;
// EnergyCheck.SequentialDecisionsErrAtMostAtTheStatedRate measures the rate.
namespace {

/// Each incidence angle's energy, sampled until `wanted` has no more to ask: independent
/// estimates, each from its own seed, over the cores, then judged in order (the result does not
/// depend on the number of threads).
std::vector<RgbEstimate> energy_estimates(const Brdf& f, const CheckOptions& o,
                                          const SigmaWanted& wanted) {
  const std::vector<double>& angles = o.energy_theta_deg;
  std::vector<RgbEstimate> estimates(angles.size());
  core::parallel_for(static_cast<int>(angles.size()), [&](int i) {
    const double td = angles[static_cast<std::size_t>(i)];
    estimates[static_cast<std::size_t>(i)] = adaptive(
        f, spherical_direction(deg(td), 0.3), wanted,
        derive_seed(o.seed, static_cast<std::uint64_t>(td * 1000)), false, o.energy_budget);
  });
  return estimates;
}

/// The energy check's rule, as its report states it.
std::string energy_rule(const CheckOptions& o, double bound, double k, double needed) {
  return "per theta and channel, E (energy reflected for light from theta) +- k sigma against " +
         num(bound, 8) +
         ": pass when every upper bound is below it, FAIL when a lower bound is above "
         "it, inconclusive when an interval straddles it at the resolution or the budget (k = " +
         num(k, 3) + ": one-sided Student t, 15 dof, Sidak over " +
         std::to_string(o.energy_theta_deg.size()) + " angles, union bound over 3 channels and " +
         std::to_string(looks(o.energy_budget)) +
         " looks; sampling stops once decided or sigma <= " + num(needed, 3) +
         ", so |E - 1| >= " + num(3 * o.albedo_sigma, 3) + " is decided with probability " +
         num(o.power, 3) + ")";
}

}  // namespace

CheckResult check_energy(const Brdf& f, const CheckOptions& o, std::vector<EnergyPoint>* curve) {
  return timed_check("energy", [&](CheckResult& r) {
    const int tests = static_cast<int>(o.energy_theta_deg.size()) * 3;
    const double k = energy_quantile(o), needed = energy_sigma_required(o);
    const double bound = 1 + 1e-6;
    // -1 the channel fails, +1 it passes, 0 it is open
    auto decide = [&](double e, double s) {
      if (!(std::isfinite(e) && std::isfinite(s))) return -1;
      if (e - k * s > bound) return -1;
      if (e + k * s <= bound) return 1;
      return 0;
    };
    // the sigma a channel needs next: enough to decide it if the estimate stayed where it is, at
    // least the resolution's
    const SigmaWanted wanted = [&](const RgbEstimate& e) {
      double want = INFINITY;
      for (int c = 0; c < 3; ++c) {
        const int d = decide(e.value[c], e.std_error[c]);
        if (d < 0) return -1.0;  // a failed channel decides the check: no more samples here
        if (d == 0) want = std::min(want, std::abs(e.value[c] - bound) / k);
      }
      return std::isinf(want) ? -1.0 : std::max(want, needed);  // -1: every channel passed
    };
    std::pair<int, double> worst{-1, -INFINITY};
    double worst_sigma = 0;
    std::size_t evaluations = 0;
    std::string over, unresolved;
    int n_over = 0;
    const std::vector<double>& angles = o.energy_theta_deg;
    const std::vector<RgbEstimate> estimates = energy_estimates(f, o, wanted);
    bool failed = false;
    for (std::size_t a = 0; a < angles.size(); ++a) {
      const double td = angles[a];
      const RgbEstimate& e = estimates[a];
      evaluations += e.n;
      if (curve) curve->push_back({td, e});
      bool open = false;
      for (int c = 0; c < 3; ++c) {
        const bool finite = std::isfinite(e.value[c]) && std::isfinite(e.std_error[c]);
        const double s = finite ? e.std_error[c] : 0;
        const int d = decide(e.value[c], e.std_error[c]);
        n_over += d < 0;
        open = open || d == 0;
        if (d == 0) worst_sigma = std::max(worst_sigma, s);
        // the worst channel: a failure with the highest lower bound, else the highest upper bound
        const double lower = finite ? e.value[c] - k * s : INFINITY;
        const double upper = finite ? e.value[c] + k * s : INFINITY;
        const std::pair<int, double> rank = d < 0 ? std::pair{1, lower} : std::pair{0, upper};
        if (rank > worst) {
          worst = rank;
          r.value = e.value[c];
          r.std_error = s;
          over = num(td, 3) + " deg, channel " + std::to_string(c) + ": interval [" +
                 num(lower, 8) + ", " + num(upper, 8) + "]";
        }
        failed = failed || d < 0;
      }
      if (open) {
        unresolved += (unresolved.empty() ? "" : ", ") + num(td, 3);
      }
    }
    r.threshold = bound;
    r.samples = evaluations;
    r.k_sigma = k;
    r.criterion = "E + " + num(k, 3) + " sigma <= " + num(bound, 8);
    r.passed = !failed && unresolved.empty();
    r.inconclusive = !failed && !unresolved.empty();
    r.rule = energy_rule(o, bound, k, needed);
    r.detail = std::to_string(o.energy_theta_deg.size()) + " incidence angles, " +
               std::to_string(evaluations) + " samples (Owen-Sobol, BRDF sampling, 16 replicates)";
    r.detail += "; worst at " + over;
    if (n_over)
      r.detail += "; " + std::to_string(n_over) + " of " + std::to_string(tests) +
                  " (angle, channel) intervals wholly above the bound";
    if (r.inconclusive)
      r.detail += "; INCONCLUSIVE: an interval straddles the bound at theta = " + unresolved +
                  " deg after sigma " + num(worst_sigma, 3) + " (resolution " + num(needed, 3) +
                  ", budget " + std::to_string(16 * o.energy_budget) + " samples per angle)";
  });
}

CheckResult check_d_normalization(const Brdf& f, const CheckOptions&) {
  return timed_check("d_normalization", [&](CheckResult& r) {
    const MicrofacetView* m = f.microfacet();
    if (!m) {
      r.skipped = true;
      r.detail = "not a microfacet model";
      return;
    }
    r.threshold = 1e-6;
    const RgbEstimate e = refined_quadrature(
        [&](int level) {
          return pole_quadrature([&](const Vec3<double>& h) { return Rgb<double>(m->d(h) * h.z); },
                                 m->width(), {}, {}, level);
        },
        r.threshold);
    r.value = e.value.x;
    r.std_error = e.std_error.x;
    decide_band(r, 1, 3 * r.std_error);
    r.rule =
        "integral of D(m)(m.n) dm +- 3 x quadrature error against 1 +- 1e-6: pass when inside, "
        "FAIL "
        "when wholly outside, inconclusive when it straddles";
    r.detail = "lobe-adapted Gauss-Legendre quadrature over the hemisphere";
    r.bound = CheckResult::Bound::near_one;
    r.k_sigma = 3;
    r.criterion = "|x - 1| + 3 sigma <= " + num(r.threshold, 6);
  });
}

namespace {

/// The weak white furnace's integral at one wo (Heitz 2014, §6), by refined quadrature to thr:
/// over the sphere of D(h) G1(wo, h) / (4 |wo.z|) dwi, which is 1 for F = 1.
RgbEstimate furnace_integral(const MicrofacetView* m, const Vec3<double>& wo, double sx, double sy,
                             double width, double thr) {
  const double jacobian = sx * sy;
  // Heitz 2014, §6: integral over the sphere of D(h) G1(wo, h) / (4 |wo.z|) dwi = 1 for F = 1,
  // i.e. integral over h of D(h) G1(wo, h) <wo, h> / wo.z dh = 1. In the variable u with
  // h = S u / |S u|, S = diag(sx, sy, 1) the widths' ratios (sx = sy = 1, u = h, for an
  // isotropic lobe), an anisotropic lobe is round on the scale of its smaller width, and
  // dh = sx sy / |S u|^3 du. The integrand's kinks are phi breakpoints: the cut wo.h = 0,
  // (S wo).u = 0, and V-cavity's 2 (n.h)(n.wo) = wo.h (where its G1 = min(1, ...) turns), the
  // great circle h.r = 0 with r = (-wo.x, -wo.y, wo.z), (S r).u = 0.
  const Vec3<double> cuts[2] = {{sx * wo.x, sy * wo.y, wo.z}, {-sx * wo.x, -sy * wo.y, wo.z}};
  const double so = std::sqrt(cuts[0].x * cuts[0].x + cuts[0].y * cuts[0].y);
  PhiBreaks breaks = [&](double th) -> std::vector<double> {
    std::vector<double> b;
    if (so <= 0) return b;
    for (const Vec3<double>& n : cuts) {
      const double c = -n.z * std::cos(th) / (so * std::sin(th)), phi_n = std::atan2(n.y, n.x);
      if (c > -1 && c < 1) {
        b.push_back(phi_n - std::acos(c));
        b.push_back(phi_n + std::acos(c));
      }
    }
    return b;
  };
  return refined_quadrature(
      [&](int level) {
        return pole_quadrature(
            [&](const Vec3<double>& u) {
              const Vec3<double> q(sx * u.x, sy * u.y, u.z);
              const double len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
              const Vec3<double> h(q.x / len, q.y / len, q.z / len);
              const double oh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
              return Rgb<double>(
                  oh > 0 ? m->d(h) * m->g1(wo, h) * oh / wo.z * jacobian / (len * len * len) : 0.0);
            },
            width, breaks, {0.5 * core::kPi - std::atan2(so, wo.z)}, level);
      },
      thr);
}

}  // namespace

CheckResult check_white_furnace(const Brdf& f, const CheckOptions& o) {
  return timed_check("white_furnace", [&](CheckResult& r) {
    const MicrofacetView* m = f.microfacet();
    if (!m) {
      r.skipped = true;
      r.detail = "not a microfacet model";
      return;
    }
    const double thr = 1e-5 + m->g1_tolerance();
    // each angle's quadrature is independent: over the cores, then judged in order
    const std::vector<double>& angles = o.furnace_theta_deg;
    const Vec2<double> ws = m->widths();
    const double width = std::min(ws.x, ws.y), sx = ws.x / width, sy = ws.y / width;
    std::vector<RgbEstimate> estimates(angles.size());
    core::parallel_for(static_cast<int>(angles.size()), [&](int i) {
      const auto ai = static_cast<std::size_t>(i);
      const double td = angles[ai];
      const double phi =
          std::fmod(0.4 + 2.399963229728653 * static_cast<double>(ai), 2 * core::kPi);
      const Vec3<double> wo = spherical_direction(deg(td), phi);
      estimates[ai] = furnace_integral(m, wo, sx, sy, width, thr);
    });
    std::pair<int, double> worst{-1, 0.0};
    std::string at;
    std::size_t evaluations = 0;
    for (std::size_t ai = 0; ai < angles.size(); ++ai) {
      const RgbEstimate& e = estimates[ai];
      evaluations += e.n;
      // the worst angle: one whose interval is wholly outside the band, else the widest excursion
      const double dev = std::abs(e.value.x - 1), err = 3 * e.std_error.x;
      const bool finite = std::isfinite(dev) && std::isfinite(err);
      const std::pair<int, double> rank =
          !finite ? std::pair{2, 0.0}
                  : std::pair{dev - err > thr ? 1 : 0, dev - err > thr ? dev - err : dev + err};
      if (rank > worst) {
        worst = rank;
        r.value = e.value.x;
        r.std_error = e.std_error.x;
        r.threshold = thr;
        at = num(angles[ai], 3);
      }
    }
    r.samples = evaluations;
    decide_band(r, 1, 3 * r.std_error);
    r.rule =
        "integral of D G1(wo) / (4 |cos_o|) over the sphere +- 3 x quadrature error against 1 +- "
        "(1e-5 + the stated error of an approximate G1), worst theta_o: pass when inside, FAIL "
        "when "
        "wholly outside, inconclusive when it straddles";
    r.bound = CheckResult::Bound::near_one;
    r.k_sigma = 3;
    r.criterion = "|x - 1| + 3 sigma <= " + num(r.threshold, 6);
    r.detail = "weak white furnace (Heitz 2014), quadrature at " + std::to_string(angles.size()) +
               " theta_o, worst at theta_o = " + at + " deg";
    if (m->g1_tolerance() > 0)
      r.detail +=
          "; G1 is an approximation stated to be within " + num(m->g1_tolerance() * 100, 3) + "%";
  });
}

std::pair<CheckResult, CheckResult> check_sampling(const Brdf& f, const CheckOptions& o) {
  const auto t0 = Clock::now();
  CheckResult chi, w;
  chi.name = "chi2";
  w.name = "sample_weights";
  const int m = static_cast<int>(o.chi2_theta_deg.size());
  Chi2Options co;
  co.samples = o.samples;
  co.significance = sidak(o.significance, m);
  double min_p = 1, worst_w = 0;
  std::string failures, untested;
  std::size_t valid = 0;
  for (int i = 0; i < m; ++i) {
    co.seed = derive_seed(o.seed, 100 + static_cast<std::uint64_t>(i));
    const Vec3<double> wo = spherical_direction(deg(o.chi2_theta_deg[i]), 0.7);
    const Chi2Result c = chi2_test(f, wo, co);
    valid += c.valid_samples;
    const double p = c.failure.empty() || c.inconclusive ? c.p_value : 0;
    if (c.inconclusive)
      untested += " theta_o " + num(o.chi2_theta_deg[i], 3) + ": " + c.failure + ";";
    else if (!c.failure.empty())
      failures += " theta_o " + num(o.chi2_theta_deg[i], 3) + ": " + c.failure + ";";
    if (p < min_p || i == 0) {
      min_p = std::min(min_p, p);
      if (p == min_p)
        chi.detail = "worst theta_o " + num(o.chi2_theta_deg[i], 3) +
                     " deg: chi2 = " + num(c.statistic, 6) + ", dof = " + std::to_string(c.dof);
    }
    worst_w = std::max({worst_w, c.max_weight_error, c.max_pdf_error});
  }
  chi.value = min_p;
  chi.threshold = co.significance;
  chi.passed = min_p >= co.significance && untested.empty();
  chi.inconclusive = min_p >= co.significance && !untested.empty();
  chi.rule = "min p-value >= threshold (0.01, Sidak over " + std::to_string(m) + " directions)";
  chi.bound = CheckResult::Bound::at_least;
  chi.criterion = "p >= " + num(chi.threshold, 6);
  chi.detail = std::to_string(m) + " x " + std::to_string(o.samples) + " samples, " +
               std::to_string(co.theta_bins) + " x " + std::to_string(co.phi_bins) +
               " cells in lobe-scaled half-vector coordinates; " + chi.detail +
               (failures.empty() ? "" : ";" + failures) +
               (untested.empty() ? "" : "; INCONCLUSIVE:" + untested);
  chi.seconds = seconds_since(t0);
  w.value = worst_w;
  w.threshold = 1e-9;
  w.passed = worst_w <= w.threshold;
  w.criterion = "<= " + num(w.threshold, 6);
  w.rule =
      "max relative |sample() weight - f cos / pdf()| and |sample() pdf - pdf()| <= 1e-9, f from "
      "the "
      "general composition where the BRDF has one (else eval())";
  w.detail = std::to_string(valid) + " valid samples of the chi2 runs";
  return {chi, w};
}

CheckResult check_finite_nonnegative(const Brdf& f, const CheckOptions& o) {
  return timed_check("finite_nonnegative", [&](CheckResult& r) {
    std::vector<Vec3<double>> dirs;
    for (double z : {1.0, 0.999999, 0.5, 0.05, 1e-4, 1e-6, 1e-8, 0.0, -1e-8, -0.5, -1.0})
      for (double phi : {0.0, 0.3, 1.7, 3.14159}) {
        const double s = std::sqrt(std::max(0.0, 1 - z * z));
        dirs.push_back({s * std::cos(phi), s * std::sin(phi), z});
      }
    Pcg32 rng(derive_seed(o.seed, 5));
    for (int i = 0; i < 200; ++i) dirs.push_back(random_direction(rng));
    std::size_t bad = 0, below = 0, n = 0;
    std::string first;
    for (const auto& wi : dirs)
      for (const auto& wo : dirs) {
        const Rgb<double> v = f.eval(wi, wo);
        ++n;
        const bool finite = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
        const bool neg = v.x < 0 || v.y < 0 || v.z < 0;
        const bool under = (wi.z <= 0 || wo.z <= 0) && (v.x != 0 || v.y != 0 || v.z != 0);
        if (!finite || neg || under) {
          ++bad;
          below += under;
          if (first.empty()) {
            std::ostringstream s;
            s << "first at wi.z=" << wi.z << " wo.z=" << wo.z << ": f=(" << v.x << "," << v.y << ","
              << v.z << ")";
            first = s.str();
          }
        }
      }
    // Samples at grazing and normal incidence must be finite too.
    for (const auto& wo : dirs) {
      if (wo.z <= 0) continue;
      for (int i = 0; i < 64; ++i) {
        const BrdfSample s = f.sample(wo, rng.next_2d());
        ++n;
        if (s.valid && !(std::isfinite(s.pdf) && s.pdf > 0 && std::isfinite(s.weight.x) &&
                         std::isfinite(s.weight.y) && std::isfinite(s.weight.z) &&
                         s.weight.x >= 0 && s.weight.y >= 0 && s.weight.z >= 0)) {
          ++bad;
          if (first.empty()) first = "a sample with a non-finite or negative weight or pdf";
        }
      }
    }
    r.value = static_cast<double>(bad);
    r.threshold = 0;
    r.passed = bad == 0;
    r.rule = "number of NaN, Inf, negative, or below-horizon nonzero values == 0";
    r.criterion = "count = 0";
    r.detail = std::to_string(n) +
               " evaluations and samples: grazing (cos 1e-4 ... 0), normal, "
               "below-horizon and random directions";
    if (bad) r.detail += "; " + std::to_string(below) + " nonzero below the horizon; " + first;
  });
}

CheckReport run_checks(const Brdf& f, const CheckOptions& o) {
  const auto t0 = Clock::now();
  CheckReport rep;
  rep.brdf = f.name();
  auto want = [&](const std::string& n) {
    return std::find(o.skip.begin(), o.skip.end(), n) == o.skip.end();
  };
  auto skipped = [](const std::string& n) {
    CheckResult r;
    r.name = n;
    r.skipped = true;
    r.detail = "skipped on request";
    return r;
  };
  auto announce = [&](const std::string& n) {
    if (o.on_check) o.on_check(n);
  };
  auto add = [&](const std::string& n, auto&& fn) {
    if (want(n)) announce(n);
    rep.checks.push_back(want(n) ? fn() : skipped(n));
  };
  add("finite_nonnegative", [&] { return check_finite_nonnegative(f, o); });
  add("reciprocity", [&] { return check_reciprocity(f, o); });
  add("composition", [&] { return check_composition(f, o); });
  add("isotropy", [&] { return check_isotropy(f, o); });
  add("anisotropic_symmetry", [&] { return check_anisotropic_symmetry(f, o); });
  add("d_normalization", [&] { return check_d_normalization(f, o); });
  add("white_furnace", [&] { return check_white_furnace(f, o); });
  add("energy", [&] { return check_energy(f, o, &rep.energy_curve); });
  if (want("chi2") || want("sample_weights")) {
    announce(want("chi2") ? "chi2" : "sample_weights");
    auto [chi, w] = check_sampling(f, o);
    rep.checks.push_back(want("chi2") ? chi : skipped("chi2"));
    rep.checks.push_back(want("sample_weights") ? w : skipped("sample_weights"));
  } else {
    rep.checks.push_back(skipped("chi2"));
    rep.checks.push_back(skipped("sample_weights"));
  }
  rep.seconds = seconds_since(t0);
  return rep;
}

}  // namespace brdfkit::montecarlo
