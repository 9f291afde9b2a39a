#include "brdfkit/measured/checks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "brdfkit/core/format.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/montecarlo/special.hpp"

namespace brdfkit::measured {
namespace {

using montecarlo::CheckReport;
using montecarlo::CheckResult;

std::string num(double v, int significant = 4) {
  return core::format_number(v, significant);
}

double deg_of(double r) {
  return r * 180 / core::kPi;
}

CheckResult skipped(const std::string& name, const std::string& why) {
  CheckResult r;
  r.name = name;
  r.skipped = true;
  r.detail = why;
  return r;
}

CheckResult finite_check(const Table& t) {
  CheckResult r;
  r.name = "finite_nonnegative";
  std::size_t nonfinite = 0, negative = 0, missing = 0, gamut = 0;
  double lowest = 0;
  std::string first;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const Sample& s = t.samples[i];
    if (!s.valid) {
      ++missing;
      continue;
    }
    const Rgb<double>& v = s.value;
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) {
      ++nonfinite;
      if (first.empty()) first = "sample " + std::to_string(i) + " is not finite";
    } else if (s.out_of_gamut) {
      ++gamut;
    } else if (v.x < 0 || v.y < 0 || v.z < 0) {
      ++negative;
      lowest = std::min({lowest, v.x, v.y, v.z});
      if (first.empty()) first = "sample " + std::to_string(i) + " is negative";
    }
  }
  r.value = static_cast<double>(nonfinite + negative);
  r.passed = r.value == 0;
  r.rule = "number of valid samples that are NaN, Inf or negative == 0";
  r.criterion = "count = 0";
  r.detail = std::to_string(t.samples.size()) + " samples, " + std::to_string(missing) +
             " missing or masked (below the horizon or marked missing)";
  if (negative)
    r.detail += "; " + std::to_string(negative) + " with a negative channel (lowest " +
                num(lowest, 3) +
                ": instrument noise near zero, or a colour outside the sRGB gamut)";
  if (gamut)
    r.detail += "; " + std::to_string(gamut) +
                " non-negative measurements with a negative channel after conversion "
                "to linear sRGB (outside the gamut; not counted)";
  if (!first.empty()) r.detail += "; first: " + first;
  return r;
}

// Azimuth-free key of a pair for matching: (theta_i, theta_o, |phi_o - phi_i|), in degrees.
struct PairKey {
  double ti, to, dphi;
};
PairKey key(const Vec3<double>& wi, const Vec3<double>& wo) {
  const double ti = deg_of(std::acos(std::clamp(wi.z, -1.0, 1.0))),
               to = deg_of(std::acos(std::clamp(wo.z, -1.0, 1.0)));
  double d = deg_of(std::atan2(wo.y, wo.x) - std::atan2(wi.y, wi.x));
  d = std::fmod(std::fmod(d, 360) + 360, 360);
  if (d > 180) d = 360 - d;
  return {ti, to, d};
}

/// Valid samples by quantised (theta_i, theta_o, dphi), for reciprocity and isotropy pairs.
struct PairIndex {
  using Key = std::tuple<long, long, long>;
  double q;  ///< the match tolerance, deg
  std::multimap<Key, std::size_t> map;
  Key key(const PairKey& k) const {
    return std::make_tuple(std::lround(k.ti / q), std::lround(k.to / q), std::lround(k.dphi / q));
  }
  PairIndex(const Table& t, double tolerance_deg) : q(tolerance_deg) {
    for (std::size_t i = 0; i < t.samples.size(); ++i)
      if (t.samples[i].valid)
        map.emplace(key(brdfkit::measured::key(t.samples[i].wi, t.samples[i].wo)), i);
  }
};

// One matched pair: two samples of the same quantity if the property holds, `a` in a fixed
// orientation (reciprocity: the one with theta_i < theta_o; isotropy: the smaller phi_i).
struct MatchedPair {
  std::size_t a, b;
  PairKey where;
};

// The pairs' test, per channel, with the noise taken from the pairs themselves. The relative
// difference r = (f_a - f_b) / ((|f_a| + |f_b|) / 2) of a pair is pure noise when the property
// holds. Its spread depends on the level (multiplicative noise above the instrument's floor,
// additive near zero), so the pairs are sorted by level into bins of at least 50, and each bin's
// standard deviation s (about its mean, n_b - 1 degrees of freedom; never below the resolution)
// is the noise of its pairs. Two tests, each exact for Gaussian noise:
// - systematic: each bin's t = mean / (s / sqrt(n_b)), as a signed normal score through the
//   Student-t law, combined over the bins by Stouffer's sum weighted by sqrt(n_b);
// - largest: every pair's r / s against Student's t with n_b - 1 degrees of freedom, Sidak over
//   the pairs.
// The check fails when the smallest p-value is below the significance, Sidak-corrected over the
// two tests and the channels tested.
// The pair tests' minimum of pairs, and how many pairs a level bin holds, in at most kMaxBins.
constexpr std::size_t kMinPairs = 20, kBin = 50, kMaxBins = 8;

// One channel's pair test (pair_test): the relative differences of its pairs, binned by level,
// each bin's noise and t; Stouffer's Z over the bins for a systematic asymmetry, and the largest
// single difference over the pairs.
struct PairChannel {
  double p_systematic = 1, p_largest = 1, z = 0, mean = 0, noise = 0, largest_t = 0;
  std::size_t n = 0;
  std::string where;
};

std::optional<PairChannel> pair_channel(const Table& t, const std::vector<MatchedPair>& pairs,
                                        int c, const TableCheckOptions& o) {
  struct D {
    double r, level;
    const MatchedPair* p;
  };
  std::vector<D> d;
  for (const auto& p : pairs) {
    const double fa = t.f(p.a)[c], fb = t.f(p.b)[c], level = 0.5 * (std::abs(fa) + std::abs(fb));
    if (level > 0) d.push_back({(fa - fb) / level, level, &p});
  }
  if (d.size() < kMinPairs) return std::nullopt;
  std::sort(d.begin(), d.end(), [](const D& x, const D& y) { return x.level < y.level; });
  const std::size_t bins = std::clamp<std::size_t>(d.size() / kBin, 1, kMaxBins);
  PairChannel ch;
  ch.n = d.size();
  double stouffer = 0, smallest_p = 1;
  std::vector<double> noise;
  for (std::size_t b = 0; b < bins; ++b) {
    const std::size_t lo = d.size() * b / bins, hi = d.size() * (b + 1) / bins, nb = hi - lo;
    double mean = 0, var = 0;
    for (std::size_t k = lo; k < hi; ++k) mean += d[k].r;
    mean /= static_cast<double>(nb);
    for (std::size_t k = lo; k < hi; ++k) var += (d[k].r - mean) * (d[k].r - mean);
    const double nu = static_cast<double>(nb - 1),
                 sd = std::max(std::sqrt(var / nu), o.pair_resolution);
    noise.push_back(sd / std::sqrt(2.0));
    ch.mean += mean * static_cast<double>(nb) / static_cast<double>(d.size());
    // the bin's t as a normal score with its sign: Phi^-1 of its one-sided Student-t tail
    const double tb = mean / (sd / std::sqrt(static_cast<double>(nb)));
    const double tail = std::max(0.5 * montecarlo::student_t_two_sided_p(tb, nu), 1e-300);
    const double zb = tail >= 0.5 ? 0 : -montecarlo::normal_quantile(tail);
    stouffer += std::sqrt(static_cast<double>(nb)) * (tb < 0 ? -zb : zb);
    for (std::size_t k = lo; k < hi; ++k) {
      const double tk = d[k].r / sd, pk = montecarlo::student_t_two_sided_p(tk, nu);
      if (pk < smallest_p || ch.where.empty()) {
        smallest_p = pk;
        ch.largest_t = tk;
        const PairKey& w = d[k].p->where;
        ch.where = "theta_i " + num(w.ti, 3) + ", theta_o " + num(w.to, 3) + ", dphi " +
                   num(w.dphi, 3) + " deg";
      }
    }
  }
  ch.z = stouffer / std::sqrt(static_cast<double>(d.size()));
  ch.p_systematic = std::erfc(std::abs(ch.z) / std::sqrt(2.0));
  ch.p_largest = -std::expm1(static_cast<double>(d.size()) * std::log1p(-smallest_p));
  std::sort(noise.begin(), noise.end());
  ch.noise = noise[noise.size() / 2];
  return ch;
}

CheckResult pair_test(const Table& t, const std::vector<MatchedPair>& pairs,
                      const std::string& name, const TableCheckOptions& o, const std::string& what,
                      double* noise_out) {
  CheckResult r;
  r.name = name;
  if (pairs.size() < kMinPairs)
    return skipped(name, std::to_string(pairs.size()) + " " + what + " pairs in the data (within " +
                             num(o.match_tolerance_deg, 2) + " deg): " + std::to_string(kMinPairs) +
                             " are needed to estimate their noise");
  std::vector<PairChannel> channels;
  for (int c = 0; c < 3; ++c)
    if (const std::optional<PairChannel> ch = pair_channel(t, pairs, c, o)) channels.push_back(*ch);
  if (channels.empty())
    return skipped(name, "fewer than " + std::to_string(kMinPairs) + " " + what +
                             " pairs with a non-zero value in any channel");
  const double level = montecarlo::sidak(o.significance, 2 * static_cast<int>(channels.size()));
  if (noise_out) {
    *noise_out = 0;
    for (const auto& ch : channels) *noise_out = std::max(*noise_out, ch.noise);
  }
  const PairChannel* worst = &channels[0];
  for (const auto& ch : channels)
    if (std::min(ch.p_systematic, ch.p_largest) < std::min(worst->p_systematic, worst->p_largest))
      worst = &ch;
  r.value = std::min(worst->p_systematic, worst->p_largest);
  r.threshold = level;
  r.passed = r.value >= level;
  r.bound = montecarlo::CheckResult::Bound::at_least;
  r.criterion = "p >= " + num(level, 3);
  r.rule =
      "p-value of the pairs' differences, their noise estimated from the pairs (bins by "
      "level), for a systematic asymmetry (Stouffer over the bins' t) and for the largest "
      "(Student t, Sidak over the pairs); fails below the significance " +
      num(o.significance, 2) + ", Sidak over 2 tests x " + std::to_string(channels.size()) +
      " channels";
  const char* rgb = "RGB";
  const int c = static_cast<int>(worst - channels.data());
  r.detail = std::to_string(pairs.size()) + " pairs; channel " + std::string(1, rgb[c]) + ": " +
             std::to_string(worst->n) + " tested, noise of one sample " + num(worst->noise, 3) +
             " relative (the median over the level bins); mean difference " + num(worst->mean, 3) +
             " (Z = " + num(worst->z, 3) + ", p = " + num(worst->p_systematic, 3) +
             "); largest |difference| / noise " +
             num(std::abs(worst->largest_t) / std::sqrt(2.0), 3) + " at " + worst->where +
             " (p = " + num(worst->p_largest, 3) + " over the pairs)";
  return r;
}

/// (wi, wo) against (wo, wi), up to a common rotation about n: each sample with theta_i <
/// theta_o against its reciprocal, when the data holds it
CheckResult reciprocity_check(const Table& t, const PairIndex& index, const TableCheckOptions& o,
                              double* noise) {
  const double q = index.q;
  std::vector<MatchedPair> pairs;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const Sample& a = t.samples[i];
    if (!a.valid) continue;
    const PairKey k = key(a.wi, a.wo);
    if (k.to - k.ti < q) continue;  // its own partner, or the other member's orientation
    const auto range = index.map.equal_range(index.key({k.to, k.ti, k.dphi}));
    if (range.first != range.second) pairs.push_back({i, range.first->second, k});
  }
  if (pairs.empty())
    return skipped("reciprocity", "no reciprocal pairs in the data (within " + num(q, 2) + " deg)");
  return pair_test(t, pairs, "reciprocity", o, "reciprocal", noise);
}

/// pairs with the same (theta_i, theta_o, dphi) and different phi_i: the members of each such
/// group paired off in turn, so that no sample is in two pairs
CheckResult isotropy_check(const Table& t, const PairIndex& pairs_index,
                           const TableCheckOptions& o) {
  const double q = pairs_index.q;
  const auto& index = pairs_index.map;
  std::vector<MatchedPair> pairs;
  for (auto it = index.begin(); it != index.end();) {
    const auto next = index.upper_bound(it->first);
    std::vector<std::pair<double, std::size_t>> group;
    for (auto jt = it; jt != next; ++jt)
      group.push_back(
          {deg_of(std::atan2(t.samples[jt->second].wi.y, t.samples[jt->second].wi.x)), jt->second});
    std::sort(group.begin(), group.end());
    for (std::size_t g = 0; g + 1 < group.size();) {
      if (std::abs(group[g + 1].first - group[g].first) < q) {
        ++g;  // the same azimuth: not a rotation
        continue;
      }
      const std::size_t a = group[g].second;
      pairs.push_back({a, group[g + 1].second, key(t.samples[a].wi, t.samples[a].wo)});
      g += 2;
    }
    it = next;
  }
  if (pairs.empty())
    return skipped("isotropy",
                   "no pairs related by a rotation about n (every incidence shares one azimuth?)");
  return pair_test(t, pairs, "isotropy", o, "rotated", nullptr);
}

/// Energy per incidence direction, by the Voronoi weights of the outgoing samples.
/// - E: the sum of f x the projected solid angle of each sample's cell.
/// - Its standard error: the noise of one sample (relative, estimated from the reciprocal pairs
///   when the data holds them, else unknown and 0) times sqrt(sum (f x weight)^2).
/// - The lower bound L: each cell counted at sqrt(f x the least f of its Voronoi neighbours),
///   which f is at least at every point of the cell if log f is concave between samples (no dip
///   narrower than the sampling). Only the neighbours whose cells touch it bound a cell; nearest
///   neighbours by distance alone lie to one side of a cell on a grid coarser in phi than in
///   theta, and let a narrow lobe's peak through (copper V-cavity on the ASTM-like grid: L 1.13
///   at 70 deg, where the true energy is 0.87).
/// FAIL where L is above 1 + allowance by more than its interval, pass where E is below it by
/// more than its interval, inconclusive otherwise (a lobe the sampling does not resolve).
// One measured incidence's energy (energy_check): E, the sum of f x each sample's projected
// solid angle (cos x its solid angle where the table gives none), its sigma from the samples'
// noise, its coverage, and the lower bound from each sample's cell at sqrt(f x the least f of
// its Voronoi neighbours), whose sigma goes to sigma_l.
IncidenceEnergy incidence_energy(const Table& t, const std::vector<std::size_t>& idx, double noise,
                                 Rgb<double>& sigma_l) {
  IncidenceEnergy e;
  const Vec3<double>& wi = t.samples[idx[0]].wi;
  e.theta_deg = deg_of(std::acos(std::clamp(wi.z, -1.0, 1.0)));
  e.phi_deg = deg_of(std::atan2(wi.y, wi.x));
  double covered = 0;
  std::vector<std::size_t> live;
  std::vector<double> w;
  std::vector<Vec3<double>> wo;
  for (std::size_t i : idx) {
    const Sample& s = t.samples[i];
    if (!s.valid) continue;
    // the cell's projected solid angle when known (exact for a constant f), else cos x solid
    // angle
    const double pw = s.projected_weight > 0 ? s.projected_weight : s.wo.z * s.weight;
    e.energy += t.f(i) * pw;
    live.push_back(i);
    w.push_back(pw);
    wo.push_back(s.wo);
    covered += s.weight;
    ++e.samples;
  }
  const VoronoiCells cells = voronoi_cells(wo);
  Rgb<double> var_e{0}, var_l{0};
  for (std::size_t j = 0; j < live.size(); ++j) {
    const Rgb<double> fj = t.f(live[j]);
    Rgb<double> least = fj;
    for (std::size_t q : cells.neighbours[j]) {
      const Rgb<double> fq = t.f(live[q]);
      for (int c = 0; c < 3; ++c) least[c] = std::min(least[c], fq[c]);
    }
    for (int c = 0; c < 3; ++c) {
      const double low = std::sqrt(std::max(0.0, fj[c]) * std::max(0.0, least[c])) * w[j];
      e.lower[c] += low;
      var_e[c] += (fj[c] * w[j]) * (fj[c] * w[j]);
      var_l[c] += low * low;
    }
  }
  for (int c = 0; c < 3; ++c) {
    e.sigma[c] = noise * std::sqrt(var_e[c]);
    sigma_l[c] = noise * std::sqrt(var_l[c]);
  }
  e.coverage = covered / (2 * core::kPi);
  return e;
}

CheckResult energy_check(const Table& t, const TableCheckOptions& o, double noise,
                         std::vector<IncidenceEnergy>* energy_rows) {
  std::map<std::tuple<long, long, long>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const auto& w = t.samples[i].wi;
    groups[{std::lround(w.x * 1e6), std::lround(w.y * 1e6), std::lround(w.z * 1e6)}].push_back(i);
  }
  std::size_t tested = 0;
  for (const auto& [k, idx] : groups) tested += idx.size() >= 8;
  if (tested == 0)
    return skipped("energy", "no incidence direction has 8 or more samples to integrate over");
  // one-sided, Sidak over the incidences and channels
  const double z = montecarlo::normal_quantile(
      1 - montecarlo::sidak(o.significance, 3 * static_cast<int>(tested)));
  const double bound = 1 + o.energy_allowance;
  CheckResult r;
  r.name = "energy";
  double worst = -1;
  std::string above, uncertain;
  for (const auto& [k, idx] : groups) {
    if (idx.size() < 8) continue;
    Rgb<double> sigma_l{0};  // the lower bound's
    IncidenceEnergy e = incidence_energy(t, idx, noise, sigma_l);
    int c = 0;
    for (int ch = 1; ch < 3; ++ch)
      if (e.energy[ch] > e.energy[c]) c = ch;
    bool fails = false, passes = true;
    for (int ch = 0; ch < 3; ++ch) {
      fails = fails || e.lower[ch] - z * sigma_l[ch] > bound;
      passes = passes && e.energy[ch] + z * e.sigma[ch] <= bound;
    }
    e.above_one = fails;
    const double m = e.energy[c];
    const std::string at = num(e.theta_deg, 3) + " deg (E = " + num(m, 4) + " +- " +
                           num(e.sigma[c], 2) + ", lower bound " + num(e.lower[c], 4) + ")";
    if (fails)
      above += (above.empty() ? "" : ", ") + at;
    else if (!passes)
      uncertain += (uncertain.empty() ? "" : ", ") + at;
    if (m > worst) {
      worst = m;
      r.value = m;
      r.std_error = e.sigma[c];
    }
    if (energy_rows) energy_rows->push_back(e);
  }
  r.threshold = bound;
  r.passed = above.empty() && uncertain.empty();
  r.k_sigma = z;
  r.criterion = "E + " + num(z, 3) + " sigma <= " + num(bound, 6);
  r.inconclusive = above.empty() && !uncertain.empty();
  r.rule =
      "per measured incidence: E = sum of f x the projected solid angle of its Voronoi cell, "
      "sigma its noise (from the reciprocal pairs' spread; 0 where the data has none); "
      "lower bound L: each cell at sqrt(f x the least f of its Voronoi neighbours); fails "
      "if L - z sigma_L > 1 + allowance, passes if E + z sigma <= 1 + allowance (z = " +
      num(z, 3) + ", one-sided, Sidak over incidences and channels), else inconclusive";
  r.detail = std::to_string(tested) + " incidence directions; noise of one sample " +
             (noise > 0 ? num(noise, 3) + " relative (from the reciprocal pairs)"
                        : std::string("not known (no reciprocal pairs): sigma 0")) +
             (above.empty() ? "" : "; the lower bound is above 1 at theta_i = " + above) +
             (uncertain.empty() ? ""
                                : "; E is above 1, its lower bound is not (a lobe the sampling "
                                  "does not resolve) at theta_i = " +
                                      uncertain);
  return r;
}

}  // namespace

CheckReport check_table(const Table& t, const TableCheckOptions& o,
                        std::vector<IncidenceEnergy>* energy_rows) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckReport rep;
  rep.brdf = t.source;
  rep.checks.push_back(finite_check(t));
  const PairIndex index(t, o.match_tolerance_deg);
  double noise = 0;
  rep.checks.push_back(reciprocity_check(t, index, o, &noise));
  rep.checks.push_back(isotropy_check(t, index, o));
  rep.checks.push_back(energy_check(t, o, noise, energy_rows));
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

CheckReport check_merl(const MerlBrdf& m, const TableCheckOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckReport rep;
  rep.brdf = m.name();
  rep.checks.push_back(finite_check(m.merl().to_table(m.name())));
  rep.checks.push_back(
      skipped("reciprocity", "holds by the MERL format: phi_d is folded by reciprocity"));
  rep.checks.push_back(skipped("isotropy", "holds by the MERL format: there is no phi_h"));
  CheckResult e = montecarlo::check_energy(m, o.mc, &rep.energy_curve);
  rep.checks.push_back(e);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace brdfkit::measured
