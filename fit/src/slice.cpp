#include "brdfkit/fit/slice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include "brdfkit/measured/merl.hpp"

namespace brdfkit::fit {

namespace {
// pixel (x, y)'s directions; false below the horizon (those pixels stay 0 and invalid)
bool pixel(const Slice& s, int x, int y, Vec3<double>& wi, Vec3<double>& wo) {
  const double u = (x + 0.5) / s.width;
  const double theta_h = u * u * 0.5 * core::kPi, theta_d = (y + 0.5) / s.height * 0.5 * core::kPi;
  measured::from_half_diff(theta_h, theta_d, s.phi_d, wi, wo);
  return wi.z > 0 && wo.z > 0;
}
}  // namespace

Slice data_slice(const Lookup& data, double phi_d) {
  Slice s;
  s.phi_d = phi_d;
  const std::size_t n = static_cast<std::size_t>(s.width * s.height);
  s.data.assign(n, Rgb<double>(0));
  s.model.assign(n, Rgb<double>(0));
  s.valid.assign(n, false);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Vec3<double> wi, wo;
      if (!pixel(s, x, y, wi, wo)) continue;
      const std::size_t i = static_cast<std::size_t>(y * s.width + x);
      Rgb<double> f;
      if (data(wi, wo, f)) {
        s.data[i] = f;
        s.valid[i] = true;
      }
    }
  return s;
}

void fill_model(Slice& s, const Material& model) {
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Vec3<double> wi, wo;
      if (pixel(s, x, y, wi, wo))
        s.model[static_cast<std::size_t>(y * s.width + x)] = eval_material(model, wi, wo);
    }
}

Slice residual_slice(const Lookup& data, const Material& model, double phi_d) {
  Slice s = data_slice(data, phi_d);
  fill_model(s, model);
  return s;
}

Lookup nearest_lookup(const measured::Table& t, double max_deg) {
  // The valid samples binned by the cells of wi's and wo's projections onto the xy plane, a
  // grid of n x n cells over [-1, 1]^2 for each. Two directions within max_deg of each other are
  // at most a chord 2 sin(max_deg / 2) apart, and so are their projections; with cells at
  // least that wide, every candidate's wi lies in the 3 x 3 cells around the query's wi, and its
  // wo in those around the query's wo. The query visits those 81 cell pairs instead of every
  // sample, and returns what the brute-force search over all samples returns: the largest
  // wi.wi' + wo.wo', the lowest index among equals.
  struct Index {
    double cos_max = 1;
    int n = 1;
    std::vector<std::uint64_t> keys;  ///< sorted: cell pair << 32 | sample index
  };
  auto index = std::make_shared<Index>();
  index->cos_max = std::cos(max_deg * core::kPi / 180);
  const double chord = 2 * std::sin(0.5 * std::min(max_deg, 180.0) * core::kPi / 180);
  // n^4 cell pairs fit in the key's upper 32 bits (n <= 255); a coarser grid stays exact
  index->n = std::clamp(static_cast<int>(2 / std::max(chord, 1e-6)), 1, 255);
  const int n = index->n;
  auto cell = [n](const Vec3<double>& w) {
    auto c = [n](double v) { return std::clamp(static_cast<int>((v + 1) * 0.5 * n), 0, n - 1); };
    return c(w.y) * n + c(w.x);
  };
  auto pair_of = [n](int ci, int co) {
    return static_cast<std::uint64_t>(ci) * static_cast<std::uint64_t>(n) * n +
           static_cast<std::uint64_t>(co);
  };
  if (t.samples.size() > 0xffffffffu)
    throw std::length_error("nearest_lookup: more than 2^32 samples");
  index->keys.reserve(t.samples.size());
  for (std::size_t k = 0; k < t.samples.size(); ++k) {
    const auto& s = t.samples[k];
    if (s.valid) index->keys.push_back(pair_of(cell(s.wi), cell(s.wo)) << 32 | k);
  }
  std::sort(index->keys.begin(), index->keys.end());
  return
      [&t, index, cell, pair_of](const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) {
        const int m = index->n, ci = cell(wi), co = cell(wo);
        const int xi = ci % m, yi = ci / m, xo = co % m, yo = co / m;
        double best = -1;
        std::size_t at = 0;
        for (int ay = std::max(0, yi - 1); ay <= std::min(m - 1, yi + 1); ++ay)
          for (int ax = std::max(0, xi - 1); ax <= std::min(m - 1, xi + 1); ++ax)
            for (int by = std::max(0, yo - 1); by <= std::min(m - 1, yo + 1); ++by)
              for (int bx = std::max(0, xo - 1); bx <= std::min(m - 1, xo + 1); ++bx) {
                const std::uint64_t key = pair_of(ay * m + ax, by * m + bx);
                auto it = std::lower_bound(index->keys.begin(), index->keys.end(), key << 32);
                for (; it != index->keys.end() && (*it >> 32) == key; ++it) {
                  const std::size_t k = static_cast<std::size_t>(*it & 0xffffffffu);
                  const auto& s = t.samples[k];
                  const double a = s.wi.x * wi.x + s.wi.y * wi.y + s.wi.z * wi.z,
                               b = s.wo.x * wo.x + s.wo.y * wo.y + s.wo.z * wo.z;
                  if (a < index->cos_max || b < index->cos_max) continue;
                  if (a + b > best || (a + b == best && k < at)) best = a + b, at = k;
                }
              }
        if (best < 0) return false;
        f = t.f(at);
        return true;
      };
}

}  // namespace brdfkit::fit
