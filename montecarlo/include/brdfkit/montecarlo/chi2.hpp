// Chi-square test of a sampler against its pdf, in the design of Mitsuba's chi2.py and pbrt's
// bsdfs_test.cpp: a histogram of sampled directions over equal-solid-angle cells of the full
// sphere (cos theta x phi), compared with N times the pdf integrated over each cell. The
// expected counts are not renormalised, so a pdf that is off by a constant factor fails.
// The same samples check that sample()'s weight and pdf agree with eval() and pdf().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfkit/brdf/brdf.hpp"

namespace brdfkit::montecarlo {

struct Chi2Options {
  int cos_bins = 51;            ///< odd, so no bin edge sits on the horizon
  int phi_bins = 50;
  std::size_t samples = 1 << 17;
  double significance = 0.01;   ///< per test (apply sidak() for several)
  double min_expected = 5;      ///< cells expecting fewer are pooled
  std::uint64_t seed = 1;
};

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 0;
  bool passed = false;
  std::string failure;         ///< set when the test failed before the statistic
  std::size_t valid_samples = 0;
  double pdf_integral = 0;     ///< integral of pdf over the sphere
  // per-sample consistency (over valid samples)
  double max_weight_error = 0; ///< max relative |weight - f cos / pdf()| over channels
  double max_pdf_error = 0;    ///< max relative |sample().pdf - pdf()|
  std::vector<double> observed, expected;  ///< per cell, cos-major
};

Chi2Result chi2_test(const Brdf& f, const Vec3<double>& wo, const Chi2Options& o);

}  // namespace brdfkit::montecarlo
