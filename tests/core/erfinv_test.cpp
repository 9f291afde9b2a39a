#include "brdfkit/core/erfinv.hpp"

#include <cmath>

#include <gtest/gtest.h>

TEST(Erfinv, InvertsErf) {
  for (double x = -0.999999; x < 1; x += 0.0137)
    EXPECT_NEAR(std::erf(brdfkit::core::erfinv(x)), x, 2e-16) << x;
  for (double e : {1e-8, 1e-12}) {
    const double x = 1 - e, tail = 1 - x;  // the tail of the rounded x, exactly
    EXPECT_NEAR(std::erfc(brdfkit::core::erfinv(x)), tail, 1e-9 * tail);
  }
}
