// Chi-square test of a sampler against its pdf, in the design of Mitsuba's chi2.py and pbrt's
// bsdfs_test.cpp: a histogram of sampled directions, compared with N times the pdf integrated
// over each cell. The cells partition the sphere of wi through the half vector h of (wi, wo),
// in coordinates scaled to the lobe: t = (2/pi) atan(tan(theta_h / 2) / (w/2)) (w the
// microfacet width, 1 without one) and phi_h, so a lobe of any alpha spreads over many cells
// (on a fixed grid of the sphere a narrow lobe fell into one cell and could not be tested).
// The expected counts are not renormalised; a pdf that integrates to more than 1 fails before
// the statistic. The same samples check sample()'s weight and pdf against the composition
// (or eval()) and pdf().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfkit/brdf/brdf.hpp"

namespace brdfkit::montecarlo {

struct Chi2Options {
  int theta_bins = 50;  ///< cells in t (theta_h, scaled to the lobe)
  int phi_bins = 50;    ///< cells in phi_h
  int min_dof = 20;     ///< fewer degrees of freedom after pooling: inconclusive
  std::size_t samples = 1 << 17;
  double significance = 0.01;  ///< per test (apply sidak() for several)
  double min_expected = 5;     ///< cells expecting fewer are pooled
  std::uint64_t seed = 1;
};

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 0;
  bool passed = false;
  std::string failure;        ///< set when the test failed before the statistic
  bool inconclusive = false;  ///< too few populated cells to test the shape (dof < min_dof)
  std::size_t valid_samples = 0;
  double pdf_integral = 0;  ///< integral of pdf over the sphere
  // per-sample consistency (over valid samples)
  double max_weight_error = 0;             ///< max relative |weight - f cos / pdf()| over channels
  double max_pdf_error = 0;                ///< max relative |sample().pdf - pdf()|
  std::vector<double> observed, expected;  ///< per cell, t-major
};

Chi2Result chi2_test(const Brdf& f, const Vec3<double>& wo, const Chi2Options& o);

}  // namespace brdfkit::montecarlo
