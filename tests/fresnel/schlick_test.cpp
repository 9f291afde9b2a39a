#include "brdfkit/fresnel/schlick.hpp"

#include <gtest/gtest.h>

#include "brdfkit/fresnel/dielectric.hpp"
#include "reference.hpp"

namespace {

using brdfkit::fresnel_dielectric;
using brdfkit::fresnel_schlick;

TEST(FresnelSchlick, F0FromIorMatchesExactAtNormalIncidence) {
  // The notes' f = ((1 - n1/n2) / (1 + n1/n2))^2, with the missing parenthesis restored.
  for (double n2 : {1.33, 1.5, 2.4})
    EXPECT_NEAR(brdfkit::schlick_f0_from_ior(1.0, n2), fresnel_dielectric(1.0, n2), 1e-16);
  EXPECT_NEAR(brdfkit::schlick_f0_from_ior(1.5, 1.0), fresnel_dielectric(-1.0, 1.5), 1e-16);
  EXPECT_DOUBLE_EQ(fresnel_schlick(1.0, 0.04), 0.04);
  EXPECT_DOUBLE_EQ(fresnel_schlick(0.0, 0.04), 1.0);
}

// Maximum |Schlick - exact| over angle and where it occurs.
std::pair<double, double> max_error(double eta) {
  const double f0 = fresnel_dielectric(1.0, eta);
  double worst = 0, at = 0;
  for (int i = 0; i <= 90000; ++i) {
    const double t = i / 1000.0 * M_PI / 180, c = std::cos(t);
    const double e = std::abs(fresnel_schlick(c, f0) - fresnel_dielectric(c, eta));
    if (e > worst) worst = e, at = i / 1000.0;
  }
  return {worst, at};
}

TEST(FresnelSchlick, WithinStatedBoundOfExact) {
  // shared/research/validation.md §8, computed independently: glass 0.0357 at 85.0 deg,
  // water (1.33) 0.0599 at 83.8 deg.
  const auto [glass, glass_at] = max_error(1.5);
  EXPECT_NEAR(glass, 0.0357, 5e-4);
  EXPECT_NEAR(glass_at, 85.0, 0.5);
  const auto [water, water_at] = max_error(1.33);
  EXPECT_NEAR(water, 0.0599, 5e-4);
  EXPECT_NEAR(water_at, 83.8, 0.5);
}

TEST(FresnelSchlick, HemisphericalAverageIsClosedForm) {
  // 2 integral_0^1 F(mu) mu dmu = (20 f0 + 1) / 21 for Schlick.
  for (double f0 : {0.02, 0.04, 0.5, 0.95}) {
    const double avg = brdfkit::test_support::gauss_kronrod(
        [&](double mu) { return 2 * mu * fresnel_schlick(mu, f0); }, 0, 1, 1e-14);
    EXPECT_NEAR(avg, (20 * f0 + 1) / 21, 1e-13);
  }
}

TEST(FresnelSchlick, InsideTheDenserMediumUsesTheRefractedCosine) {
  const double eta = 1.5, c40 = std::cos(40 * M_PI / 180);
  // exact 0.2453 at 40 deg inside; with the refracted cosine Schlick gives 0.246, with the
  // incident cosine it would give 0.041
  EXPECT_NEAR(brdfkit::fresnel_schlick_dielectric(-c40, eta), fresnel_dielectric(-c40, eta), 0.01);
  EXPECT_LT(fresnel_schlick(c40, 0.04), 0.05);
  EXPECT_EQ(brdfkit::fresnel_schlick_dielectric(-std::cos(45 * M_PI / 180), eta), 1.0);
  EXPECT_DOUBLE_EQ(brdfkit::fresnel_schlick_dielectric(1.0, eta), 0.04);
}

}  // namespace
