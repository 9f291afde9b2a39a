#include "brdfkit/measured/gonio.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brdfkit/measured/formats.hpp"
#include "brdfkit/montecarlo/random.hpp"

namespace brdfkit::measured {
namespace {

using montecarlo::Pcg32;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Standard normal by Box-Muller.
double normal(Pcg32& rng) {
  const double u1 = std::max(rng.next_double(), 1e-300), u2 = rng.next_double();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * core::kPi * u2);
}

// Applies the instrument's defects to one sample; false if it is missing.
bool record(const GonioOptions& o, Pcg32& rng, const Vec3<double>& wi, const Vec3<double>& wo,
            Rgb<double>& v) {
  const double cut = std::cos(o.max_theta_deg * core::kPi / 180);
  if (!(wi.z > 0 && wo.z > 0) || wi.z < cut || wo.z < cut) return false;
  if (o.missing > 0 && rng.next_double() < o.missing) return false;
  if (o.noise > 0) v *= std::exp(o.noise * normal(rng) - 0.5 * o.noise * o.noise);
  return std::isfinite(v.x + v.y + v.z);
}

}  // namespace

void add_noise(Table& t, double sigma, std::uint64_t seed) {
  if (!(sigma >= 0 && sigma <= 1))
    throw std::invalid_argument("add_noise: sigma must be in [0, 1], found " +
                                std::to_string(sigma));
  if (sigma == 0) return;
  Pcg32 rng(montecarlo::derive_seed(seed, 1));
  for (Sample& s : t.samples)
    if (s.valid) s.value *= std::exp(sigma * normal(rng) - 0.5 * sigma * sigma);
}

GonioOptions parse_grid(const std::string& text) {
  GonioOptions o;
  if (text == "merl") {
    o.grid = Grid::merl;
  } else if (text == "astm-like") {
    o.grid = Grid::astm_like;
  } else if (text.rfind("random:", 0) == 0) {
    o.grid = Grid::random;
    std::size_t used = 0;
    long n = 0;
    try {
      n = std::stol(text.substr(7), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // the cap keeps a typo from allocating until the machine runs out of memory (MERL is 1.46e6)
    constexpr long kMaxRandom = 100'000'000;
    if (used == 0 || used != text.size() - 7 || n < 1 || n > kMaxRandom ||
        !std::isdigit(static_cast<unsigned char>(text[7])))
      throw std::invalid_argument(
          "--grid random:N needs a positive integer N up to 100000000, found \"" +
          (text.size() <= 40 ? text : text.substr(0, 40) + "...") + "\"");
    o.random_count = static_cast<std::size_t>(n);
  } else {
    throw std::invalid_argument("--grid: expected merl, astm-like or random:N, found \"" + text +
                                "\"");
  }
  return o;
}

Merl measure_merl(const Brdf& f, const GonioOptions& o) {
  Merl m;
  Pcg32 rng(montecarlo::derive_seed(o.seed, 31));
  for (int i = 0; i < kMerlThetaH; ++i)
    for (int j = 0; j < kMerlThetaD; ++j)
      for (int k = 0; k < kMerlPhiD; ++k) {
        const HalfDiff c = Merl::bin_centre(i, j, k);
        Vec3<double> wi, wo;
        from_half_diff(c.theta_h, c.theta_d, c.phi_d, wi, wo);
        Rgb<double> v = f.eval(wi, wo);
        if (record(o, rng, wi, wo, v))
          m.set(Merl::index(i, j, k), v);
        else
          m.set_missing(Merl::index(i, j, k));
      }
  return m;
}

Table measure(const Brdf& f, const GonioOptions& o, const std::string& description) {
  if (o.grid == Grid::merl) {
    Table t = measure_merl(f, o).to_table("virtual gonioreflectometer");
    t.description = description;
    return t;
  }
  Table t;
  t.source = "virtual gonioreflectometer";
  t.format = o.grid == Grid::astm_like ? "astm" : "csv";
  t.description = description;
  t.colour = "linear RGB as evaluated";
  Pcg32 rng(montecarlo::derive_seed(o.seed, 37));
  auto add = [&](const Vec3<double>& wi, const Vec3<double>& wo) {
    Sample s;
    s.wi = wi;
    s.wo = wo;
    s.value = f.eval(wi, wo);
    s.valid = record(o, rng, wi, wo, s.value);
    t.samples.push_back(s);
  };
  const double d = core::kPi / 180;
  if (o.grid == Grid::astm_like) {
    for (int ti = 10; ti <= 80; ti += 10)
      for (int to = 0; to <= 85; to += 5)
        for (int po = 0; po < 360; po += 15) {
          if (to == 0 && po > 0) continue;
          add(dir(ti * d, 0), dir(to * d, po * d));
        }
  } else {
    Pcg32 dirs(montecarlo::derive_seed(o.seed, 41));
    auto uniform = [&] {
      const double z = dirs.next_double(), r = std::sqrt(std::max(0.0, 1 - z * z)),
                   p = 2 * core::kPi * dirs.next_double();
      return Vec3<double>(r * std::cos(p), r * std::sin(p), z);
    };
    for (std::size_t i = 0; i < o.random_count; ++i) {
      const Vec3<double> wi = uniform();
      add(wi, uniform());
    }
  }
  assign_solid_angle_weights(t);
  return t;
}

}  // namespace brdfkit::measured
