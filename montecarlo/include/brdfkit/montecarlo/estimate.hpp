// A Monte Carlo result always carries its uncertainty.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::montecarlo {

/// value +- std_error from n evaluations of the integrand.
struct Estimate {
  double value = 0;
  double std_error = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};

struct RgbEstimate {
  Rgb<double> value{0};
  Rgb<double> std_error{std::numeric_limits<double>::quiet_NaN()};
  std::size_t n = 0;
  Estimate channel(int c) const { return {value[c], std_error[c], n}; }
};

/// Mean and standard error of the mean of a set of independent values (replicate means, or
/// i.i.d. samples).
inline Estimate mean_and_error(const std::vector<double>& v, std::size_t n_evaluations) {
  Estimate e;
  e.n = n_evaluations;
  if (v.empty()) return e;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  e.value = mean;
  if (v.size() < 2) return e;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  e.std_error = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return e;
}

}  // namespace brdfkit::montecarlo
