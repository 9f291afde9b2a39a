// The fit's metrics and sample selection (fit.hpp): select_samples, the weighted median, the log
// ratio's floor, and every metric of one or more materials on the selected samples in one pass.
#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <thread>

#include "brdfkit/brdf/batch.hpp"
#include "brdfkit/core/huge_pages.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"
#include "shape_lanes.hpp"

namespace brdfkit::fit {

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

namespace detail {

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
namespace {

// The metrics' pass works a tile of samples at a time (evaluate_with_floor).
constexpr std::size_t kTile = 256;
// The transcendentals (log1p, cbrt, log) a tile at a time, on SIMD lanes where the fitter's
// are (detail::transform): the data's and each material's, then the sums sample by sample.
// t[l][c][i]: loss l's transform of channel c of sample i; lg[i]: log(luminance + lift)
struct Planes {
  double t[3][3][kTile];
  double lg[kTile];
};

// A tile's weighted sums into acc: the three losses, the relative RMSE's numerator and
// denominator (lum: the model's luminance, b: the data's f cos), the squared log ratios and the
// weights.
void add_tile_sums(std::array<double, 7>& acc, const measured::Table& sel, std::size_t t0,
                   std::size_t tn, const double* lum, const double* b, const Planes& data,
                   const Planes& model) {
  for (std::size_t i = 0; i < tn; ++i) {
    const double w = sel.samples[t0 + i].weight;
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 3; ++l)
        acc[static_cast<std::size_t>(l)] += w * core::sqr(model.t[l][c][i] - data.t[l][c][i]);
    const double a = lum[i] * sel.samples[t0 + i].wi.z;
    acc[3] += w * (a - b[i]) * (a - b[i]);
    acc[4] += w * b[i] * b[i];
    const double d = model.lg[i] - data.lg[i];
    acc[5] += w * d * d;
    acc[6] += w;
  }
}

// The metrics from their sums (add_tile_sums, over every part).
Metrics metrics_from_sums(const std::array<double, 7>& e, std::size_t samples, double lift) {
  Metrics m;
  m.samples = samples;
  m.ngan_l2 = std::sqrt(e[0] / 3);
  m.log = std::sqrt(e[1] / 3);
  m.cube_root = std::sqrt(e[2] / 3);
  m.rel_rmse = e[4] > 0 ? std::sqrt(e[3] / e[4]) : 0;
  m.log_ratio_floor = lift;
  m.log_ratio_rms = e[6] > 0 ? std::sqrt(e[5] / e[6]) : 0;
  return m;
}

}  // namespace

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
            add_tile_sums(partial[static_cast<std::size_t>(part) * nm + k], sel, t0, tn, lum, b,
                          *data, *model);
          }
        }
      });
  std::vector<Metrics> out(nm);
  for (std::size_t k = 0; k < nm; ++k) {
    std::array<double, 7> e{};
    for (int part = 0; part < parts; ++part)
      for (std::size_t q = 0; q < e.size(); ++q)
        e[q] += partial[static_cast<std::size_t>(part) * nm + k][q];
    out[k] = metrics_from_sums(e, sel.samples.size(), lift);
  }
  return out;
}

Metrics evaluate_with_floor(const measured::Table& sel, const Material& p, double lift) {
  return evaluate_with_floor(sel, std::vector<const Material*>{&p}, lift).front();
}

}  // namespace detail

Metrics evaluate(const measured::Table& sel, const Material& m) {
  return detail::evaluate_with_floor(sel, m, detail::log_ratio_floor(sel));
}

Metrics evaluate(const measured::Table& sel, const MaterialParams<double>& p) {
  Material m;
  m.params = p;
  return evaluate(sel, m);
}

}  // namespace brdfkit::fit
