// Monte Carlo integration over the hemisphere, with error bars.
//
// Every estimator runs R independent randomisations ("replicates") of an N-point set and
// reports the mean of the R estimates with std_error = sd / sqrt(R). This is valid for
// randomised QMC, where the points inside one replicate are not independent; for independent
// random points with R = 1 the i.i.d. sample variance is used instead.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/montecarlo/estimate.hpp"
#include "brdfkit/montecarlo/random.hpp"

namespace brdfkit::montecarlo {

/// How points of the unit square become directions.
enum class Mapping {
  uniform,  ///< uniform on the hemisphere, pdf 1 / (2 pi)
  cosine,   ///< cosine-weighted, pdf cos / pi
  brdf,     ///< the BRDF's own sample() (importance sampling)
};
std::string to_string(Mapping m);
Mapping mapping_from_string(const std::string& s);  ///< throws std::invalid_argument

/// Uniform hemisphere direction from u; pdf 1 / (2 pi).
inline Vec3<double> sample_uniform_hemisphere(const Vec2<double>& u) {
  const double z = u.x, r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * core::kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

struct IntegratorOptions {
  PointSet points = PointSet::sobol_owen;
  Mapping mapping = Mapping::brdf;
  std::size_t samples = 1024;  ///< points per replicate (a power of 2 for Sobol)
  int replicates = 16;
  std::uint64_t seed = 1;
};

/// Directional albedo, the rendering quantity: E(wo) = integral f(wi, wo) cos_i dwi.
RgbEstimate directional_albedo(const Brdf& f, const Vec3<double>& wo, const IntegratorOptions& o);

/// Energy reflected for light arriving from wi, the course notes' energy conservation
/// integral: integral f(wi, wo) cos_o dwo <= 1. Equal to directional_albedo for a reciprocal
/// BRDF; for a non-reciprocal one, this is the physically meaningful bound.
RgbEstimate reflected_energy(const Brdf& f, const Vec3<double>& wi, const IntegratorOptions& o);

/// Integral over the hemisphere of a scalar function of direction (mapping uniform or cosine).
Estimate integrate_hemisphere(const std::function<double(const Vec3<double>&)>& g,
                              const IntegratorOptions& o);

}  // namespace brdfkit::montecarlo
