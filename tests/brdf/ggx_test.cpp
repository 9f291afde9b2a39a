// GGX (brdf/ggx.hpp) against closed forms and independent quadrature (tests/common/reference.hpp,
// adaptive Gauss-Kronrod, unrelated to the library's quadrature):
//   * D is normalised: integral of D(m) (m.n) dm = 1;
//   * Lambda is D's: the projected area of the visible microfacets is that of the surface,
//     integral of max(0, wo.m) D(m) dm = (1 + Lambda(wo)) wo.z (Heitz 2014, eq. 17 and 43),
//     the weak white furnace of Smith's G1;
//   * the closed forms at a point, and the relation to Beckmann at equal alpha.
#include "brdfkit/brdf/ggx.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "brdfkit/brdf/cook_torrance.hpp"
#include "brdfkit/brdf/material.hpp"
#include "brdfkit/core/error.hpp"
#include "reference.hpp"

namespace {

using namespace brdfkit;
using test_support::hemisphere_integral;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// theta breakpoints that resolve a lobe of width alpha (GGX's tail is long: up to 1e3 alpha)
double lobe_integral(const std::function<double(const Vec3<double>&)>& g, double alpha) {
  auto at = [&](double s) { return std::atan(alpha * s); };
  return hemisphere_integral([&](double t, double p) { return g(dir(t, p)); }, 1e-10,
                             {at(0.25), at(0.5), at(1), at(2), at(4), at(8), at(16), at(64)});
}

struct Alphas {
  double x, y;
};
const Alphas kAlphas[] = {{0.05, 0.05}, {0.3, 0.3}, {1.0, 1.0}, {0.3, 0.05}, {0.08, 0.6}};

TEST(Ggx, DIsNormalised) {
  for (const Alphas& a : kAlphas) {
    const double i = lobe_integral([&](const Vec3<double>& m) { return ggx_d(m, a.x, a.y) * m.z; },
                                   std::min(a.x, a.y));
    EXPECT_NEAR(i, 1.0, 2e-8) << a.x << "," << a.y;
    // power, through the same quadrature: D x (1 + 1e-6 cos theta_m), a defect of a few 1e-7 in
    // the integral that depends on the lobe's shape, is outside the tolerance
    const double bad = lobe_integral(
        [&](const Vec3<double>& m) { return ggx_d(m, a.x, a.y) * m.z * (1 + 1e-6 * m.z); },
        std::min(a.x, a.y));
    EXPECT_GT(std::abs(bad - 1.0), 2e-8) << a.x << "," << a.y;
  }
}

// up to 89.5 deg, where a Lambda 1% off in a bump over 87-89 deg (issue 32) is 0.5% off
TEST(Ggx, LambdaIsTheProjectedAreaOfItsD) {
  for (const Alphas& a : kAlphas)
    for (double theta_deg : {0.0, 30.0, 60.0, 80.0, 88.0, 89.5})
      for (double phi : {0.0, 0.7, 1.9}) {
        const Vec3<double> wo = dir(theta_deg * M_PI / 180, phi);
        const double area = lobe_integral(
            [&](const Vec3<double>& m) {
              return std::max(0.0, wo.x * m.x + wo.y * m.y + wo.z * m.z) * ggx_d(m, a.x, a.y);
            },
            std::min(a.x, a.y));
        const double want = (1 + ggx_lambda(wo, a.x, a.y)) * wo.z;
        EXPECT_NEAR(area / want, 1.0, 1e-6)
            << a.x << "," << a.y << " theta " << theta_deg << " phi " << phi;
      }
}

TEST(Ggx, ClosedFormsAtAPoint) {
  // at the normal D = 1 / (pi ax ay), the same peak as Beckmann's at equal alpha
  for (const Alphas& a : kAlphas) {
    EXPECT_NEAR(ggx_d(Vec3<double>(0, 0, 1), a.x, a.y), 1 / (M_PI * a.x * a.y),
                1e-12 / (a.x * a.y));
    EXPECT_NEAR(ggx_d(Vec3<double>(0, 0, 1), a.x, a.y), beckmann_d(Vec3<double>(0, 0, 1), a.x, a.y),
                1e-12 / (a.x * a.y));
  }
  // isotropic alpha 0.5 at theta_m = 30 deg: tan^2 = 1/3, cos^4 = 9/16,
  // D = 1 / (pi 0.25 (9/16) (1 + (1/3) / 0.25)^2) = 1 / (pi 0.25 (9/16) (49/9))
  EXPECT_NEAR(ggx_d(dir(M_PI / 6, 1.0), 0.5, 0.5), 1 / (M_PI * 0.25 * (9.0 / 16) * (49.0 / 9)),
              1e-12);
  // Lambda at theta = 60 deg, alpha 0.5: t = (0.5 tan 60)^2 = 0.75, (-1 + sqrt(1.75)) / 2
  EXPECT_NEAR(ggx_lambda(dir(M_PI / 3, 0.4), 0.5, 0.5), (-1 + std::sqrt(1.75)) / 2, 1e-15);
  EXPECT_EQ(ggx_lambda(Vec3<double>(0, 0, 1), 0.5, 0.5), 0.0);
  // below the horizon D = 0 and G1 = 0
  EXPECT_EQ(ggx_d(Vec3<double>(0.6, 0, -0.8), 0.3, 0.3), 0.0);
  EXPECT_EQ(smith_g1_of(Vec3<double>(0.6, 0, -0.8), Vec3<double>(0, 0, 1),
                        ggx_lambda(Vec3<double>(0.6, 0, -0.8), 0.3, 0.3)),
            0.0);
  // near the normal the Lambda form does not cancel: t = 1e-20 gives 2.5e-21, not 0
  EXPECT_NEAR(ggx_lambda(dir(1e-10, 0), 1.0, 1.0) / 2.5e-21, 1.0, 1e-12);
}

TEST(Ggx, LongerTailsThanBeckmannAtEqualAlpha) {
  // equal peak, and at 3 alpha of slope GGX is far above Beckmann (slope^-4 against exp)
  const double alpha = 0.2;
  const Vec3<double> m = dir(std::atan(3 * alpha), 0);
  EXPECT_GT(ggx_d(m, alpha, alpha), 50 * beckmann_d(m, alpha, alpha));
}

// Sampling densities integrate to one (the chi-square tests in tests/montecarlo check their
// shape against the samplers).
TEST(Ggx, SamplingPdfsIntegrateToOne) {
  for (const Alphas& a : kAlphas) {
    const double dpdf = lobe_integral(
        [&](const Vec3<double>& m) { return ggx_d_sampling_pdf(m, a.x, a.y); }, std::min(a.x, a.y));
    EXPECT_NEAR(dpdf, 1.0, 2e-8) << a.x << "," << a.y;
    for (double theta_deg : {0.0, 45.0, 85.0}) {
      const Vec3<double> wo = dir(theta_deg * M_PI / 180, 0.3);
      const double v =
          lobe_integral([&](const Vec3<double>& m) { return ggx_visible_pdf(wo, m, a.x, a.y); },
                        std::min(a.x, a.y));
      EXPECT_NEAR(v, 1.0, 1e-6) << a.x << "," << a.y << " theta " << theta_deg;
    }
  }
}

// Through the material: "ggx" in JSON, with height-correlated Smith, is GGX D times
// 1 / (1 + Lambda_i + Lambda_o), in float, double and Jet alike.
TEST(Ggx, TheMaterialTermsAreGgxs) {
  MaterialParams<double> p;
  p.distribution = Distribution::ggx;
  p.masking = Masking::smith_correlated;
  p.alpha_x = 0.25, p.alpha_y = 0.1;
  const Vec3<double> wi = dir(0.6, 0.2), wo = dir(1.1, 2.5);
  const HalfVector<double> g = half_vector(wi, wo);
  EXPECT_EQ(microfacet_d(p, g.h), ggx_d(g.h, 0.25, 0.1));
  EXPECT_DOUBLE_EQ(microfacet_g(p, wi, wo, g.h),
                   1 / (1 + ggx_lambda(wi, 0.25, 0.1) + ggx_lambda(wo, 0.25, 0.1)));
  const MaterialParams<float> pf = cast_params<float>(p);
  const Vec3<float> wif(float(wi.x), float(wi.y), float(wi.z)),
      wof(float(wo.x), float(wo.y), float(wo.z));
  const Rgb<double> fd = eval_material(p, wi, wo);
  const Rgb<float> ff = eval_material(pf, wif, wof);
  EXPECT_NEAR(ff.x / fd.x, 1.0, 1e-5);
}

// "ggx" in material JSON, isotropic and anisotropic; its Lambda has no rational form
TEST(Ggx, MaterialJson) {
  const Material m = parse_material(
      R"({"model":"cook_torrance","distribution":"ggx","alpha_x":0.3,"alpha_y":0.1,
          "masking":"smith_separable","fresnel":{"type":"none"}})",
      "ggx.json");
  EXPECT_EQ(m.params.distribution, Distribution::ggx);
  EXPECT_EQ(material_to_json(material_from_json(material_to_json(m), "again.json")),
            material_to_json(m));
  try {
    parse_material(R"({"model":"cook_torrance","distribution":"ggx","alpha":0.3,
                       "masking":"smith_correlated","smith_form":"rational",
                       "fresnel":{"type":"none"}})",
                   "rational.json");
    FAIL() << "GGX with a rational Smith form accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key \"smith_form\""), std::string::npos) << e.what();
  }
  MaterialParams<double> p;
  p.distribution = Distribution::ggx;
  p.smith_form = SmithForm::rational;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
