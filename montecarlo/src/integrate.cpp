#include "brdfkit/montecarlo/integrate.hpp"

#include <stdexcept>

#include "brdfkit/brdf/lambert.hpp"

namespace brdfkit::montecarlo {

std::string to_string(Mapping m) {
  switch (m) {
    case Mapping::uniform:
      return "uniform";
    case Mapping::cosine:
      return "cosine";
    default:
      return "brdf";
  }
}

Mapping mapping_from_string(const std::string& s) {
  if (s == "uniform") return Mapping::uniform;
  if (s == "cosine") return Mapping::cosine;
  if (s == "brdf") return Mapping::brdf;
  throw std::invalid_argument("unknown mapping \"" + s + "\" (uniform | cosine | brdf)");
}

namespace {

// Runs `one(u)` -> Rgb contribution over R replicates of the point set.
template <class F>
RgbEstimate replicate(const IntegratorOptions& o, F&& one) {
  if (o.samples == 0 || o.replicates < 1)
    throw std::invalid_argument("integrator: samples and replicates must be >= 1");
  const auto r_count = static_cast<std::size_t>(o.replicates);
  std::vector<double> means[3];
  Rgb<double> sum{0}, sum2{0};
  for (std::size_t r = 0; r < r_count; ++r) {
    const auto pts = generate_points(o.points, o.samples, derive_seed(o.seed, r));
    Rgb<double> acc{0};
    for (const auto& u : pts) {
      const Rgb<double> v = one(u);
      acc += v;
      sum2 += v * v;
    }
    sum += acc;
    for (int c = 0; c < 3; ++c) means[c].push_back(acc[c] / static_cast<double>(o.samples));
  }
  RgbEstimate e;
  e.n = o.samples * r_count;
  for (int c = 0; c < 3; ++c) {
    const Estimate ec = mean_and_error(means[c], e.n);
    e.value[c] = ec.value;
    e.std_error[c] = ec.std_error;
    if (r_count == 1 && o.points == PointSet::random) {
      const double n = static_cast<double>(e.n);
      const double var = (sum2[c] - sum[c] * sum[c] / n) / (n - 1);
      e.std_error[c] = std::sqrt(std::max(var, 0.0) / n);
    }
  }
  return e;
}

// wo is the fixed direction, w the integration variable; eval(w) gives f with the right
// argument order; the cosine is taken at w.
template <class Eval>
RgbEstimate integrate_brdf(const Brdf& f, const Vec3<double>& fixed, const IntegratorOptions& o,
                           Eval&& eval) {
  return replicate(o, [&](const Vec2<double>& u) -> Rgb<double> {
    switch (o.mapping) {
      case Mapping::uniform: {
        const Vec3<double> w = sample_uniform_hemisphere(u);
        return eval(w) * (w.z * 2 * core::kPi);
      }
      case Mapping::cosine: {
        const Vec3<double> w = sample_cosine_hemisphere(u);
        return w.z > 0 ? eval(w) * core::kPi : Rgb<double>(0);
      }
      case Mapping::brdf:
      default: {
        // the direction only: the weight's f is in the sampler's argument order, not eval's
        const BrdfSample s = f.sample_direction(fixed, u);
        if (!s.valid) return Rgb<double>(0);
        return eval(s.wi) * (s.wi.z / s.pdf);
      }
    }
  });
}

}  // namespace

RgbEstimate directional_albedo(const Brdf& f, const Vec3<double>& wo, const IntegratorOptions& o) {
  return integrate_brdf(f, wo, o, [&](const Vec3<double>& wi) { return f.eval(wi, wo); });
}

RgbEstimate reflected_energy(const Brdf& f, const Vec3<double>& wi, const IntegratorOptions& o) {
  // The sampler draws the direction paired with its fixed argument; used here for the
  // outgoing direction it is an importance sampler of f(wi, .), exact for reciprocal BRDFs.
  return integrate_brdf(f, wi, o, [&](const Vec3<double>& wo) { return f.eval(wi, wo); });
}

Estimate integrate_hemisphere(const std::function<double(const Vec3<double>&)>& g,
                              const IntegratorOptions& o) {
  if (o.mapping == Mapping::brdf)
    throw std::invalid_argument("integrate_hemisphere: mapping must be uniform or cosine");
  const RgbEstimate e = replicate(o, [&](const Vec2<double>& u) -> Rgb<double> {
    if (o.mapping == Mapping::uniform) {
      const Vec3<double> w = sample_uniform_hemisphere(u);
      return Rgb<double>(g(w) * 2 * core::kPi);
    }
    const Vec3<double> w = sample_cosine_hemisphere(u);
    return Rgb<double>(w.z > 0 ? g(w) * core::kPi / w.z : 0.0);
  });
  return e.channel(0);
}

}  // namespace brdfkit::montecarlo
