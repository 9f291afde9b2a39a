// Measured (or tabulated) BRDF data as a list of samples, the common currency of the readers,
// the virtual gonioreflectometer, the measured-data checks and the fitter.
#pragma once

#include <string>
#include <vector>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::measured {

/// What the stored values are: the BRDF f, or f cos(theta_i) (some instruments report the
/// cosine-weighted quantity; ALTA's INV_STERADIAN_COSINE_FACTOR).
enum class Quantity { brdf, brdf_cos };

struct Sample {
  Vec3<double> wi, wo;   ///< local frame, unit vectors (conventions.hpp)
  Rgb<double> value{0};  ///< as stored (see Table::quantity); grey data in all 3 channels
  bool valid = true;     ///< false: missing or masked (MERL's negative values)
  /// The measurement itself is non-negative but its conversion to linear sRGB is not (a
  /// saturated colour outside the sRGB gamut); not a defect of the data.
  bool out_of_gamut = false;
  double weight = 1;  ///< the (wi, wo) measure the sample stands for, for fitting losses
  /// For scattered data with many samples per incidence: the projected solid angle
  /// (integral of cos theta_o) of the sample's Voronoi cell, for energy integrals; 0 if unknown.
  double projected_weight = 0;
};
// the two flags share one 8-byte slot: a MERL fit's table is ~910k samples, fresh memory
static_assert(sizeof(Sample) == 96);

/// Whether a fit whose cut-off angle has cosine cos_cutoff uses the sample: valid, theta_i and
/// theta_o within the cut-off, weight > 0 (fit::select_samples, Merl::to_table with a cut-off).
inline bool fitted_sample(const Sample& s, double cos_cutoff) {
  return s.valid && s.wi.z >= cos_cutoff && s.wo.z >= cos_cutoff && s.weight > 0;
}

struct Table {
  std::string source;  ///< file name
  std::string format;  ///< "merl", "astm", "csv", "alta"
  std::string description;
  Quantity quantity = Quantity::brdf;
  int channels = 3;    ///< 1 for monochrome data (value copied to all channels)
  std::string colour;  ///< "linear sRGB (D65)", "XYZ", "grey", ...
  std::vector<Sample> samples;

  /// The BRDF of sample i (divides by cos(theta_i) for brdf_cos data; 0 if cos <= 0).
  Rgb<double> f(std::size_t i) const {
    const Sample& s = samples[i];
    if (quantity == Quantity::brdf) return s.value;
    return s.wi.z > 0 ? s.value / s.wi.z : Rgb<double>(0);
  }
  /// A copy of everything but the samples (a table is ~100 bytes per sample; MERL has 1.46M).
  Table without_samples() const {
    Table t;
    t.source = source, t.format = format, t.description = description, t.quantity = quantity;
    t.channels = channels, t.colour = colour;
    return t;
  }
  std::size_t valid_count() const {
    std::size_t n = 0;
    for (const auto& s : samples) n += s.valid;
    return n;
  }
};

std::string to_string(Quantity q);

}  // namespace brdfkit::measured
