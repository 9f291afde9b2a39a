// Spectral values to CIE XYZ and linear sRGB, for the spectral columns of ASTM files.
//
// X = sum f(l) S(l) xbar(l) / sum S(l) ybar(l) over the file's wavelengths (the rectangle
// rule), with S = CIE illuminant D65 and the CIE 1931 2-degree observer (data/cie/, CC BY-SA
// 4.0, CIE); a spectrally flat f = 1 has Y = 1. XYZ -> linear sRGB by the IEC 61966-2-1 matrix.
// With 400-700 nm at 10 nm a flat f = 1 maps to linear sRGB within 1% of (1, 1, 1).
#pragma once

#include <filesystem>
#include <vector>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::measured {

class Colorimetry {
 public:
  /// Reads cie1931_2deg_xyz.csv and cie_d65.csv from `dir`. Throws core::InputError.
  static Colorimetry load(const std::filesystem::path& dir);
  /// XYZ of a spectrum sampled at `wavelengths_nm` (integers within 360-830 nm).
  Vec3<double> xyz(const std::vector<double>& wavelengths_nm,
                   const std::vector<double>& values) const;

 private:
  std::vector<double> xbar_, ybar_, zbar_, d65_;  // indexed by nm - 360
};

Rgb<double> xyz_to_linear_srgb(const Vec3<double>& xyz);

/// Where brdfkit's data files are: $BRDFKIT_DATA_DIR, else the installed share/brdfkit next to
/// the executable, else the source tree's data/ (compiled in).
std::filesystem::path data_dir();

}  // namespace brdfkit::measured
