#include "brdfkit/montecarlo/chi2.hpp"

#include <gtest/gtest.h>

#include "brdfkit/montecarlo/special.hpp"
#include "mutants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::montecarlo;

std::string ct(double ax, double ay, const char* masking) {
  return std::string(R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":)") + std::to_string(ax) +
         R"(,"alpha_y":)" + std::to_string(ay) + R"(,"masking":")" + masking +
         R"(","fresnel":{"type":"none"}})";
}

TEST(Chi2, BeckmannSamplersMatchTheirPdfs) {
  // D-sampling and visible-normal sampling, isotropic and anisotropic, normal to grazing.
  struct Case { double ax, ay; const char* masking; SpecularSampling s; };
  const Case cases[] = {{0.1, 0.1, "v_cavity", SpecularSampling::d},
                        {0.5, 0.5, "smith_correlated", SpecularSampling::visible},
                        {0.2, 0.05, "smith_correlated", SpecularSampling::visible},
                        {0.2, 0.05, "v_cavity", SpecularSampling::d}};
  const double thetas[] = {0, 45, 80};
  const int tests = 4 * 3;
  Chi2Options o;
  o.samples = 1 << 17;
  o.significance = sidak(0.01, tests);
  int i = 0;
  for (const Case& c : cases)
    for (double t : thetas) {
      const AnalyticBrdf f(test_support::material(ct(c.ax, c.ay, c.masking)), c.s);
      o.seed = static_cast<std::uint64_t>(++i);
      const Vec3<double> wo(std::sin(t * M_PI / 180) * std::cos(0.3), std::sin(t * M_PI / 180) * std::sin(0.3),
                            std::cos(t * M_PI / 180));
      const Chi2Result r = chi2_test(f, wo, o);
      EXPECT_TRUE(r.passed) << c.ax << "," << c.ay << " " << c.masking << " theta " << t << ": p = "
                            << r.p_value << " " << r.failure;
      EXPECT_LT(r.max_weight_error, 1e-9);
      EXPECT_LE(r.pdf_integral, 1.0 + 1e-6);
    }
}

TEST(Chi2, LambertCosineSampling) {
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":0.5})"));
  const Chi2Result r = chi2_test(f, {0, 0, 1}, Chi2Options{});
  EXPECT_TRUE(r.passed) << r.p_value;
  EXPECT_NEAR(r.pdf_integral, 1.0, 1e-6);
}

}  // namespace
