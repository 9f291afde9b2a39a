#include "brdfkit/brdf/gaussian.hpp"

#include <gtest/gtest.h>

#include "brdfkit/brdf/beckmann.hpp"
#include "reference.hpp"

namespace {

using brdfkit::Vec3;

TEST(GaussianD, ProjectedAreaIsOne) {
  for (double m : {0.01, 0.05, 0.1, 0.3, 0.5, 1.0, 2.0, 10.0}) {
    const double k = brdfkit::gaussian_d_norm(m);
    const double integral = brdfkit::test_support::hemisphere_integral(
        [&](double t, double p) {
          const Vec3<double> h(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
          return brdfkit::gaussian_d(h, m, k) * std::cos(t);
        },
        1e-10, {m / 2, m, 2 * m, 4 * m});
    EXPECT_NEAR(integral, 1.0, 1e-8) << m;
  }
}

TEST(GaussianD, NormalisationTendsToThePlanarGaussian) {
  // For small m the hemisphere is a plane: integral exp(-t^2/m^2) 2 pi t dt = pi m^2.
  for (double m : {1e-4, 1e-3, 1e-2})
    EXPECT_NEAR(brdfkit::gaussian_d_norm(m) * M_PI * m * m, 1.0, m * m);
}

TEST(GaussianD, CloseToBeckmannForSmallAngles) {
  const double m = 0.05, k = brdfkit::gaussian_d_norm(m);
  for (double t : {0.0, 0.02, 0.05, 0.1}) {
    const Vec3<double> h(std::sin(t), 0, std::cos(t));
    const double ratio = brdfkit::gaussian_d(h, m, k) / brdfkit::beckmann_d(h, m, m);
    EXPECT_NEAR(ratio, 1.0, 0.02) << t;
  }
}

}  // namespace
