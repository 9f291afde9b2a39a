// The residual image's nearest-sample lookup for scattered data: binned by direction, it returns
// exactly what a search over every sample returns, on any table size, any radius and any
// sampling (random directions, and a few incidences with many samples each, as a
// gonioreflectometer gives, duplicates included).
#include "brdfkit/fit/slice.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "brdfkit/montecarlo/random.hpp"

namespace {

using namespace brdfkit;

Vec3<double> direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Vec3<double> random_upper(montecarlo::Pcg32& rng) {
  const Vec2<double> u = rng.next_2d();
  return direction(std::acos(u.x), 2 * core::kPi * u.y);
}

// the search over every sample (the lookup before it was binned)
bool brute_force(const measured::Table& t, double max_deg, const Vec3<double>& wi,
                 const Vec3<double>& wo, std::size_t& at) {
  const double c = std::cos(max_deg * core::kPi / 180);
  double best = -1;
  for (std::size_t k = 0; k < t.samples.size(); ++k) {
    const auto& s = t.samples[k];
    if (!s.valid) continue;
    const double a = s.wi.x * wi.x + s.wi.y * wi.y + s.wi.z * wi.z,
                 b = s.wo.x * wo.x + s.wo.y * wo.y + s.wo.z * wo.z;
    if (a < c || b < c) continue;
    if (a + b > best) best = a + b, at = k;
  }
  return best >= 0;
}

RC_GTEST_PROP(NearestLookup, EqualsTheSearchOverEverySample, ()) {
  const int n = *rc::gen::inRange(0, 3000);
  const double max_deg = *rc::gen::element(0.2, 1.0, 3.0, 7.5, 20.0, 90.0);
  const bool few_incidences = *rc::gen::arbitrary<bool>();
  const std::uint64_t seed = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
  montecarlo::Pcg32 rng(seed);
  measured::Table t;
  std::vector<Vec3<double>> incidences;
  for (int i = 0; i < 4; ++i) incidences.push_back(random_upper(rng));
  for (int k = 0; k < n; ++k) {
    measured::Sample s;
    s.wi = few_incidences ? incidences[static_cast<std::size_t>(k % 4)] : random_upper(rng);
    s.wo = random_upper(rng);
    // every seventh sample repeats the one before (equal distances: the lowest index wins)
    if (k % 7 == 6) s.wi = t.samples.back().wi, s.wo = t.samples.back().wo;
    s.value = Rgb<double>(k);
    s.valid = k % 5 != 3;
    t.samples.push_back(s);
  }
  const fit::Lookup lookup = fit::nearest_lookup(t, max_deg);
  for (int q = 0; q < 300; ++q) {
    Vec3<double> wi, wo;
    if (n > 0 && q % 2 == 0) {
      // near a sample, within about max_deg: most of these find one
      const measured::Sample& s = t.samples[rng.next_u32() % static_cast<std::uint32_t>(n)];
      const double r = max_deg * core::kPi / 180;
      auto near = [&](const Vec3<double>& w) {
        Vec3<double> v =
            w +
            Vec3<double>(rng.next_2d().x - 0.5, rng.next_2d().x - 0.5, rng.next_2d().x - 0.5) * r;
        return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      };
      wi = near(s.wi), wo = near(s.wo);
    } else {
      wi = random_upper(rng), wo = random_upper(rng);
    }
    std::size_t expected = 0;
    const bool found = brute_force(t, max_deg, wi, wo, expected);
    Rgb<double> f(-1);
    RC_ASSERT(lookup(wi, wo, f) == found);
    if (found) RC_ASSERT(f.x == static_cast<double>(expected));
  }
}

}  // namespace
