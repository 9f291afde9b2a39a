// Directional albedo of Beckmann + Smith against an independent reference: nested adaptive
// Gauss-Kronrod over (theta_i, phi_i) in the test (reference.hpp). The library's Monte Carlo
// estimate must be within 1e-4 (and within 5 sigma), its quadrature within 1e-6.
#include <gtest/gtest.h>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/montecarlo/quadrature.hpp"
#include "mutants.hpp"
#include "reference.hpp"

namespace {

using namespace brdfkit;

double reference_albedo(const Brdf& f, const Vec3<double>& wo, double alpha) {
  const double to = std::acos(wo.z);
  // theta breakpoints around the mirror direction so the adaptive rule sees the lobe
  return brdfkit::test_support::hemisphere_integral(
      [&](double t, double p) {
        const Vec3<double> wi(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
        return f.eval(wi, wo).x * wi.z;
      },
      1e-9,
      {to - 4 * alpha, to - 2 * alpha, to - alpha, to, to + alpha, to + 2 * alpha, to + 4 * alpha});
}

TEST(DirectionalAlbedo, BeckmannSmithAgreesWithIndependentQuadrature) {
  for (const char* masking : {"smith_correlated", "smith_separable"})
    for (double alpha : {0.1, 0.3, 0.7})
      for (double theta_deg : {0.0, 30.0, 60.0, 80.0}) {
        const AnalyticBrdf f(brdfkit::test_support::material(
            std::string(R"({"model":"cook_torrance","distribution":"beckmann","alpha":)") +
            std::to_string(alpha) + R"(,"masking":")" + masking +
            R"(","fresnel":{"type":"none"}})"));
        const double t = theta_deg * M_PI / 180;
        const Vec3<double> wo(std::sin(t), 0, std::cos(t));
        const double ref = reference_albedo(f, wo, alpha);
        const montecarlo::RgbEstimate q = montecarlo::albedo_quadrature(f, wo, alpha);
        const montecarlo::RgbEstimate mc = montecarlo::adaptive_albedo(f, wo, 2e-5, 7);
        EXPECT_NEAR(q.value.x, ref, 1e-6)
            << masking << " alpha " << alpha << " theta " << theta_deg;
        EXPECT_NEAR(mc.value.x, ref, 1e-4)
            << masking << " alpha " << alpha << " theta " << theta_deg;
        EXPECT_NEAR(mc.value.x, ref, 5 * mc.std_error.x + 1e-7) << "sigma " << mc.std_error.x;
        EXPECT_LE(ref, 1.0 + 1e-8);
      }
}

// GGX with height-correlated Smith (F = 1), alpha 0.05 to 1, normal to 85 degrees: the
// library's quadrature and Monte Carlo against the same independent adaptive reference.
TEST(DirectionalAlbedo, GgxSmithAgreesWithIndependentQuadrature) {
  for (double alpha : {0.05, 0.3, 1.0})
    for (double theta_deg : {0.0, 60.0, 85.0}) {
      const AnalyticBrdf f(brdfkit::test_support::material(
          std::string(R"({"model":"cook_torrance","distribution":"ggx","alpha":)") +
          std::to_string(alpha) + R"(,"masking":"smith_correlated","fresnel":{"type":"none"}})"));
      const double t = theta_deg * M_PI / 180;
      const Vec3<double> wo(std::sin(t), 0, std::cos(t));
      const double ref = reference_albedo(f, wo, alpha);
      const montecarlo::RgbEstimate q = montecarlo::albedo_quadrature(f, wo, alpha);
      const montecarlo::RgbEstimate mc = montecarlo::adaptive_albedo(f, wo, 2e-5, 7);
      EXPECT_NEAR(q.value.x, ref, 1e-6) << "alpha " << alpha << " theta " << theta_deg;
      EXPECT_NEAR(mc.value.x, ref, 1e-4) << "alpha " << alpha << " theta " << theta_deg;
      EXPECT_NEAR(mc.value.x, ref, 5 * mc.std_error.x + 1e-7) << "sigma " << mc.std_error.x;
      EXPECT_LE(ref, 1.0 + 1e-8);
    }
}

TEST(DirectionalAlbedo, LambertIsItsAlbedo) {
  const AnalyticBrdf f(
      brdfkit::test_support::material(R"({"model":"lambert","kd":[0.2,0.5,0.9]})"));
  for (double t : {0.0, 0.7, 1.4}) {
    const Vec3<double> wo(std::sin(t), 0, std::cos(t));
    const montecarlo::RgbEstimate q = montecarlo::albedo_quadrature(f, wo, 1.0);
    const montecarlo::RgbEstimate mc = montecarlo::adaptive_albedo(f, wo, 1e-4, 3);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(q.value[c], f.material().params.kd[c], 1e-9);
      EXPECT_NEAR(mc.value[c], f.material().params.kd[c], 1e-12);  // cosine sampling: zero variance
    }
  }
}

}  // namespace
