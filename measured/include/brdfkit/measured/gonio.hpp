// The virtual gonioreflectometer: tabulates any Brdf on a measurement grid, with the defects
// of a real instrument (multiplicative noise, missing samples, a grazing cut-off). It is the
// ground truth of the fitting tests.
#pragma once

#include <cstdint>
#include <string>

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/measured/merl.hpp"
#include "brdfkit/measured/table.hpp"

namespace brdfkit::measured {

enum class Grid {
  merl,       ///< MERL's 90 x 90 x 180 half/difference bins, at their centres
  astm_like,  ///< theta_i 10..80 deg step 10 at phi_i = 0; theta_o 0..85 step 5, phi_o step 15
  random,     ///< N pairs, wi and wo uniform on the hemisphere
};

struct GonioOptions {
  Grid grid = Grid::merl;
  std::size_t random_count = 100000;
  double noise = 0;    ///< sigma of log-normal multiplicative noise: v exp(sigma n - sigma^2/2)
  double missing = 0;  ///< fraction of samples dropped at random
  double max_theta_deg = 90;  ///< samples with theta_i or theta_o beyond are missing
  std::uint64_t seed = 1;
};

/// Parses "merl", "astm-like" or "random:N". Throws std::invalid_argument.
GonioOptions parse_grid(const std::string& text);

/// Tabulates f. For the MERL grid use measure_merl to get the file-format object.
Table measure(const Brdf& f, const GonioOptions& o, const std::string& description);
Merl measure_merl(const Brdf& f, const GonioOptions& o);

/// The instrument's noise on a table measured otherwise (the sphere method's samples): each
/// valid sample's value times exp(sigma n - sigma^2 / 2), n standard normal, one n per sample
/// (all channels), as measure() applies it; the stream is seeded by `seed` alone. sigma = 0
/// leaves the table as it is. Throws std::invalid_argument for sigma outside [0, 1] or NaN.
void add_noise(Table& t, double sigma, std::uint64_t seed);

}  // namespace brdfkit::measured
