// The inverse error function, for inverse-CDF sampling (Beckmann slopes, normal quantiles).
#pragma once

#include <cmath>
#include <limits>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::core {

/// Giles 2010's single-precision approximation of erf^-1(x), x in (-1, 1), alone: within ~4e-7
/// (relative) where erf^-1 is below ~3.3 (|x| < 1 - 1e-6), the start of erfinv()'s Halley steps;
/// a cheap first guess for other inversions (sample_beckmann_visible).
inline double erfinv_approx(double x) {
  double w = -std::log((1.0 - x) * (1.0 + x)), p;
  if (w < 5.0) {
    w -= 2.5;
    p = 2.81022636e-08;
    p = 3.43273939e-07 + p * w;
    p = -3.5233877e-06 + p * w;
    p = -4.39150654e-06 + p * w;
    p = 0.00021858087 + p * w;
    p = -0.00125372503 + p * w;
    p = -0.00417768164 + p * w;
    p = 0.246640727 + p * w;
    p = 1.50140941 + p * w;
  } else {
    w = std::sqrt(w) - 3.0;
    p = -0.000200214257;
    p = 0.000100950558 + p * w;
    p = 0.00134934322 + p * w;
    p = -0.00367342844 + p * w;
    p = 0.00573950773 + p * w;
    p = -0.0076224613 + p * w;
    p = 0.00943887047 + p * w;
    p = 1.00167406 + p * w;
    p = 2.83297682 + p * w;
  }
  return p * x;
}

/// erf^-1(x) for x in (-1, 1): Giles 2010, "Approximating the erfinv function" (single
/// precision branch, erfinv_approx()), refined to double precision by Halley steps on
/// erf(y) = x, until a step is below 1e-6 of y (the error after it, cubic in the step's, is then
/// below double's rounding): one step over most of the range (Giles' is good to ~4e-7), more in
/// the far tails beyond its single-precision domain. Within 1.3 ulp of a long-double reference
/// (Erfinv.WithinAnUlp...); four fixed Newton steps, as before, cost 2.7x as much and, with the
/// residual formed from erfc near 0, were ~2e4 ulp off there.
inline double erfinv(double x) {
  if (!(x > -1.0)) return -std::numeric_limits<double>::infinity();
  if (!(x < 1.0)) return std::numeric_limits<double>::infinity();
  double y = erfinv_approx(x);
  for (int i = 0; i < 8; ++i) {
    // The residual erf(y) - x: from erf near 0, from erfc on either tail, where erf(y) and x
    // agree in all their leading digits.
    const double r = std::abs(y) < 0.5 ? std::erf(y) - x
                     : y > 0           ? (1.0 - x) - std::erfc(y)
                                       : std::erfc(-y) - (1.0 + x);
    const double t = r / (2.0 / core::kSqrtPi * std::exp(-y * y));  // the Newton step
    // Halley: erf'' = -2 y erf'
    const double step = t / (1.0 + y * t);
    y -= step;
    if (std::abs(step) <= 1e-6 * std::abs(y)) break;
  }
  return y;
}

}  // namespace brdfkit::core
