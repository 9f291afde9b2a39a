#include "brdfkit/brdf/smith.hpp"

#include <gtest/gtest.h>

#include "brdfkit/brdf/v_cavity.hpp"

namespace {

using brdfkit::SmithForm;
using brdfkit::Vec3;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

TEST(SmithG1, ZeroOnTheHorizonOneAtNormal) {
  const Vec3<double> n(0, 0, 1);
  for (auto f : {SmithForm::exact, SmithForm::rational}) {
    EXPECT_EQ(brdfkit::smith_g1(Vec3<double>(1, 0, 0), n, 0.3, 0.3, f), 0.0);
    // near the horizon Lambda ~ 1 / (2 a sqrt(pi)) (exact) or 1 / (3.535 a) (rational)
    const double a = std::cos(M_PI / 2 - 1e-9) / (0.3 * std::sin(M_PI / 2 - 1e-9));
    const double slope = f == SmithForm::exact ? 2 * std::sqrt(M_PI) : 3.535;
    EXPECT_NEAR(brdfkit::smith_g1(dir(M_PI / 2 - 1e-9, 0), n, 0.3, 0.3, f), slope * a,
                1e-6 * slope * a);
    EXPECT_EQ(brdfkit::smith_g1(n, n, 0.3, 0.3, f), 1.0);
  }
}

TEST(SmithG, CorrelatedIsAtLeastSeparable) {
  for (double a : {0.05, 0.3, 1.0})
    for (double ti = 0; ti < 1.55; ti += 0.1)
      for (double to = 0; to < 1.55; to += 0.1) {
        const Vec3<double> wi = dir(ti, 0), wo = dir(to, 2.0);
        Vec3<double> h = wi + wo;
        h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
        const double c = brdfkit::smith_g_correlated(wi, wo, h, a, a, SmithForm::exact);
        const double s = brdfkit::smith_g_separable(wi, wo, h, a, a, SmithForm::exact);
        EXPECT_GE(c, s - 1e-15);
        EXPECT_LE(c, 1.0);
      }
}

TEST(SmithG, MirrorConfigurationAtGrazingVersusVCavity) {
  // theta_i = theta_o = 85 deg, mirror pair, alpha = 0.5 (validation.md §5, computed there):
  // V-cavity G = 1, Smith 0.301 (height-correlated) and 0.214 (separable).
  const double t = 85 * M_PI / 180;
  const Vec3<double> wi = dir(t, 0), wo = dir(t, M_PI), h(0, 0, 1);
  EXPECT_DOUBLE_EQ(brdfkit::v_cavity_g(wi, wo, h), 1.0);
  EXPECT_NEAR(brdfkit::smith_g_correlated(wi, wo, h, 0.5, 0.5, SmithForm::exact), 0.301, 5e-4);
  EXPECT_NEAR(brdfkit::smith_g_separable(wi, wo, h, 0.5, 0.5, SmithForm::exact), 0.214, 5e-4);
}

TEST(SmithLambda, AnisotropicUsesTheProjectedAlpha) {
  // Along +x the anisotropic Lambda is the isotropic one with alpha_x, along +y with alpha_y.
  for (double t : {0.3, 1.0, 1.4}) {
    EXPECT_NEAR(brdfkit::beckmann_lambda(dir(t, 0), 0.4, 0.1),
                brdfkit::beckmann_lambda(dir(t, 0), 0.4, 0.4), 1e-15);
    EXPECT_NEAR(brdfkit::beckmann_lambda(dir(t, M_PI / 2), 0.4, 0.1),
                brdfkit::beckmann_lambda(dir(t, M_PI / 2), 0.1, 0.1), 1e-15);
  }
}

}  // namespace
