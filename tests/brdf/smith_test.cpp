#include "brdfkit/brdf/smith.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "brdfkit/brdf/ggx.hpp"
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

// GGX's and the rational Lambda are evaluated as ratios, and G over one division from two of
// them (smith.hpp): against Lambda from its definition (the rational form in a = 1 /
// (alpha tan), Walter 2007 eq. 27, beckmann_lambda_rational_a; GGX's t / (2 (1 + sqrt(1 + t)))
// in long double), and G1 = 1 / (1 + Lambda), G1 G1 and 1 / (1 + Lambda_i + Lambda_o) from
// those, to 1e-14 relative (times the rational numerator's condition number), over directions from
// the normal to 1e-6 off the horizon, isotropic and anisotropic. Mutant: 1.262 for the rational
// form's 1.259 fails it.
TEST(SmithLambda, RatioFormsAreTheirDefinitions) {
  using brdfkit::LambdaRatio;
  const auto ggx_def = [](const Vec3<double>& w, double ax, double ay) {
    const long double t =
        (std::pow((long double)(ax * w.x), 2) + std::pow((long double)(ay * w.y), 2)) /
        ((long double)w.z * w.z);
    return static_cast<double>(t / (2 * (1 + std::sqrt(1 + t))));
  };
  const auto rational_def = [](const Vec3<double>& w, double ax, double ay) {
    const double q = std::sqrt(std::pow(ax * w.x, 2) + std::pow(ay * w.y, 2));
    return q > 0 ? brdfkit::beckmann_lambda_rational_a(w.z / q) : 0.0;
  };
  std::vector<Vec3<double>> dirs;
  for (double t : {0.0, 0.2, 0.7, 1.0, 1.3, 1.5, M_PI / 2 - 1e-3, M_PI / 2 - 1e-6})
    for (double phi : {0.0, 0.9, 2.0, 4.5}) dirs.push_back(dir(t, phi));
  for (auto [ax, ay] : {std::pair{0.05, 0.05}, {0.3, 0.3}, {1.0, 1.0}, {0.6, 0.1}, {3.0, 0.5}})
    for (int rational = 0; rational < 2; ++rational)
      for (const auto& wi : dirs)
        for (const auto& wo : dirs) {
          const auto ratio = [&](const Vec3<double>& w) {
            return rational ? brdfkit::beckmann_lambda_rational_ratio(w, ax, ay)
                            : brdfkit::ggx_lambda_ratio(w, ax, ay);
          };
          const double li = rational ? rational_def(wi, ax, ay) : ggx_def(wi, ax, ay);
          const double lo = rational ? rational_def(wo, ax, ay) : ggx_def(wo, ax, ay);
          const LambdaRatio<double> ri = ratio(wi), ro = ratio(wo);
          // the rational numerator 1 - 1.259 a + 0.396 a^2 cancels towards its roots near a =
          // 1.6: the tolerance scales with its condition number, sum |terms| / |sum|
          double cond = 1;
          if (rational && ri.num > 0) {
            const double q = std::sqrt(std::pow(ax * wi.x, 2) + std::pow(ay * wi.y, 2)),
                         a = wi.z / q;
            cond = (1 + 1.259 * a + 0.396 * a * a) / std::abs(1 - 1.259 * a + 0.396 * a * a);
          }
          EXPECT_NEAR(ri.num / ri.den, li, 1e-14 * cond * li) << rational << " " << wi.z;
          Vec3<double> h = wi + wo;
          h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
          const double sep = 1 / ((1 + li) * (1 + lo)), cor = 1 / (1 + li + lo);
          EXPECT_NEAR(brdfkit::smith_g_separable_of(wi, wo, h, ri, ro), sep, 1e-14 * sep);
          EXPECT_NEAR(brdfkit::smith_g_correlated_of(wi, wo, h, ri, ro), cor, 1e-14 * cor);
        }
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
