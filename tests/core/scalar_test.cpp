#include "brdfkit/core/scalar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

namespace core = brdfkit::core;

TEST(FloatExp, WithinTwoUlpOfCorrectlyRounded) {
  double worst = 0;
  for (float x = -87.3f; x < 88.7f; x += 0.00173f) {
    const double ref = std::exp(static_cast<double>(x));
    const double rel = std::abs(core::exp(x) - ref) / ref;
    worst = std::max(worst, rel);
  }
  EXPECT_LT(worst, 2 * std::numeric_limits<float>::epsilon()) << worst;
}

TEST(FloatExp, FlushesUnderflowAndHandlesSpecialValues) {
  EXPECT_EQ(core::exp(-90.0f), 0.0f);
  EXPECT_EQ(core::exp(-std::numeric_limits<float>::infinity()), 0.0f);
  EXPECT_EQ(core::exp(std::numeric_limits<float>::infinity()),
            std::numeric_limits<float>::infinity());
  EXPECT_EQ(core::exp(89.0f), std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(core::exp(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(core::exp(0.0f), 1.0f);
  EXPECT_TRUE(std::isfinite(core::exp(88.72f)));
}

TEST(FloatErfc, RelativeErrorBelowNumericalRecipesBound) {
  // Press et al. state a fractional error below 1.2e-7. Evaluated in float, exp(-x^2 + ...)
  // adds the rounding of x^2 (relative error x^2 eps in the result) and of the polynomial.
  const double eps = std::numeric_limits<float>::epsilon();
  for (float x = -4.0f; x < 9.0f; x += 0.001f) {
    const double ref = std::erfc(static_cast<double>(x));
    const double bound = 1.2e-7 + (4 + 2.0 * x * x) * eps;
    ASSERT_LT(std::abs(core::erfc(x) - ref) / ref, bound) << x;
  }
}

TEST(OneMinusPow5, ClampsOutsideTheUnitInterval) {
  EXPECT_EQ(core::one_minus_pow5(1.0000001), 0.0);
  EXPECT_EQ(core::one_minus_pow5(-0.5), 1.0);
  EXPECT_DOUBLE_EQ(core::one_minus_pow5(0.5), 1.0 / 32);
}

}  // namespace

namespace {
TEST(FloatExpNonPositive, WithinTwoUlpOnItsDomain) {
  double worst = 0;
  for (float x = -87.3f; x <= 0.0f; x += 0.00117f) {
    const double ref = std::exp(static_cast<double>(x));
    worst = std::max(worst, std::abs(brdfkit::core::exp_nonpositive(x) - ref) / ref);
  }
  EXPECT_LT(worst, 2 * std::numeric_limits<float>::epsilon()) << worst;
  EXPECT_EQ(brdfkit::core::exp_nonpositive(-88.0f), 0.0f);
  EXPECT_EQ(brdfkit::core::exp_nonpositive(0.0f), 1.0f);
}
}  // namespace
