// The metals of data/nk in RGB by the method of OpenPBR's notes for F82-tint: the spectral
// conductor reflectance, CIE-integrated, at normal incidence gives F0 and at mu_bar = 1/7 the
// tint (fresnel/f82_tint.hpp).
//
// rgb(mu) = the linear sRGB of the spectrum R(lambda, mu) = fresnel_conductor(mu, n, k) under D65
// (CIE 1931 2-degree observer, 1 nm steps over 380-780 nm; color.hpp), divided channel by channel
// by the linear sRGB of the flat spectrum 1 over the same wavelengths, so that a perfect mirror
// is (1, 1, 1). Then f0 = rgb(1), tint = rgb(1/7) / Schlick(1/7, f0).
#pragma once

#include <string>
#include <vector>

#include "brdfkit/core/scalar.hpp"
#include "brdfkit/fresnel/nk_table.hpp"
#include "brdfkit/measured/color.hpp"

namespace brdfkit::measured {

/// The first and last wavelengths integrated, nm.
inline constexpr int kMetalFirstNm = 380, kMetalLastNm = 780;

/// The white-balanced linear sRGB of the conductor reflectance of nk at the cosine mu. Throws
/// core::InputError (naming `source`) when the table does not cover 380-780 nm.
Rgb<double> metal_reflectance_rgb(const std::vector<NkSample>& nk, const Colorimetry& c, double mu,
                                  const std::string& source);

struct MetalF82 {
  std::string name;  ///< the table's file stem, e.g. "Au_Johnson"
  Rgb<double> f0, tint;
  /// The largest |F82(mu) - rgb(mu)| over 1025 cosines mu = j / 1024 and the three channels, and
  /// where it is.
  double max_error = 0, max_error_cos = 0;
  int max_error_channel = 0;
};

/// F82-tint parameters of the table `file` (a refractiveindex.info YAML, nk_table.hpp), and
/// their error against the CIE-integrated exact conductor Fresnel.
MetalF82 metal_f82(const std::string& file, const Colorimetry& c);

/// A metal as the exact conductor Fresnel with one (eta, k) per channel: in each channel the
/// (eta, k) whose fresnel_conductor curve is nearest, in least squares over 65 cosines
/// mu = j / 64, to that channel of the CIE-integrated reflectance rgb(mu) (the one of MetalF82).
/// No conductor reflects more than 1: where rgb(1) is above it (gold's red, outside the sRGB
/// gamut), the curve falls short of it, and the error says by how much.
struct MetalConductor {
  std::string name;
  Rgb<double> eta, k;
  /// The largest |fresnel_conductor(mu, eta, k) - rgb(mu)| over 1025 cosines mu = j / 1024 and
  /// the three channels, and where it is.
  double max_error = 0, max_error_cos = 0;
  int max_error_channel = 0;
};
MetalConductor metal_conductor(const std::string& file, const Colorimetry& c);

/// The metal tables shipped in data_dir()/nk, sorted by name.
std::vector<std::string> metal_tables();

}  // namespace brdfkit::measured
