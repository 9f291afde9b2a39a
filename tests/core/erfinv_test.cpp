#include "brdfkit/core/erfinv.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

TEST(Erfinv, InvertsErf) {
  for (double x = -0.999999; x < 1; x += 0.0137)
    EXPECT_NEAR(std::erf(brdfkit::core::erfinv(x)), x, 2e-16) << x;
  for (double e : {1e-8, 1e-12}) {
    const double x = 1 - e, tail = 1 - x;  // the tail of the rounded x, exactly
    EXPECT_NEAR(std::erfc(brdfkit::core::erfinv(x)), tail, 1e-9 * tail);
  }
}

// Against a long-double inversion that does not start from erfinv: bisection on [-8, 8] to a
// width of 1e-4, then Newton (erfl near 0, erfcl on the tails). Uniform x in (-1, 1) and both
// tails out to 1e-12 from +-1: within 1.3 ulp (measured 1.18); a non-finite result fails. Four
// fixed Newton steps with the residual formed from erfc everywhere were 1.7e4 ulp off near 0
// (x ~ 5e-6).
TEST(Erfinv, WithinAnUlpAndAQuarterOfALongDoubleReference) {
  auto reference = [](double x) {
    const long double lx = x, k = 2.0L / std::sqrt(3.14159265358979323846264338327950288L);
    auto residual = [&](long double y) {  // erf(y) - x, increasing in y
      return std::fabs(y) < 0.5L ? std::erf(y) - lx
             : y > 0             ? (1.0L - lx) - std::erfc(y)
                                 : std::erfc(-y) - (1.0L + lx);
    };
    long double lo = -8, hi = 8;
    while (hi - lo > 1e-4L) (residual(0.5L * (lo + hi)) > 0 ? hi : lo) = 0.5L * (lo + hi);
    long double y = 0.5L * (lo + hi);
    for (int i = 0; i < 8; ++i) y -= residual(y) / (k * std::exp(-y * y));
    return y;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, where = 0;
  for (int i = 0; i < 200000; ++i) {
    const double t = std::pow(10.0, -12 * u(rng));
    const double x = i % 3 == 0 ? 2 * u(rng) - 1 : i % 3 == 1 ? 1 - t : t - 1;
    const long double r = reference(x);
    const double ulps =
        static_cast<double>(std::fabs(brdfkit::core::erfinv(x) - r) / std::fabs(r)) /
        std::numeric_limits<double>::epsilon();
    if (!(ulps <= worst)) worst = std::isfinite(ulps) ? ulps : INFINITY, where = x;
  }
  std::printf("largest difference %.2f ulp at x = %.17g\n", worst, where);
  EXPECT_LE(worst, 1.3) << "at x = " << where;
}
