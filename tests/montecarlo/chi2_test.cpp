#include "brdfkit/montecarlo/chi2.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "brdfkit/montecarlo/special.hpp"
#include "mutants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::montecarlo;

std::string ct(double ax, double ay, const char* masking, const char* d = "beckmann") {
  return std::string(R"({"model":"cook_torrance","distribution":")") + d + R"(","alpha_x":)" +
         std::to_string(ax) + R"(,"alpha_y":)" + std::to_string(ay) + R"(,"masking":")" + masking +
         R"(","fresnel":{"type":"none"}})";
}

void expect_samplers_match_pdfs(const char* distribution) {
  // D-sampling and visible-normal sampling, isotropic and anisotropic, normal to grazing.
  struct Case {
    double ax, ay;
    const char* masking;
    SpecularSampling s;
  };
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
      const AnalyticBrdf f(test_support::material(ct(c.ax, c.ay, c.masking, distribution)), c.s);
      o.seed = static_cast<std::uint64_t>(++i);
      const Vec3<double> wo(std::sin(t * M_PI / 180) * std::cos(0.3),
                            std::sin(t * M_PI / 180) * std::sin(0.3), std::cos(t * M_PI / 180));
      const Chi2Result r = chi2_test(f, wo, o);
      EXPECT_TRUE(r.passed) << distribution << " " << c.ax << "," << c.ay << " " << c.masking
                            << " theta " << t << ": p = " << r.p_value << " " << r.failure;
      EXPECT_LT(r.max_weight_error, 1e-9);
      EXPECT_LE(r.pdf_integral, 1.0 + 1e-6);
    }
}

TEST(Chi2, BeckmannSamplersMatchTheirPdfs) {
  expect_samplers_match_pdfs("beckmann");
}
// GGX's D-sampling (sample_ggx_d) and visible normals (Heitz 2018, sample_ggx_visible)
TEST(Chi2, GgxSamplersMatchTheirPdfs) {
  expect_samplers_match_pdfs("ggx");
}

TEST(Chi2, LambertCosineSampling) {
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":0.5})"));
  const Chi2Result r = chi2_test(f, {0, 0, 1}, Chi2Options{});
  EXPECT_TRUE(r.passed) << r.p_value;
  // the horizon cuts the half-vector cells: their quadrature loses a few 1e-6
  EXPECT_NEAR(r.pdf_integral, 1.0, 1e-5);
}

// Shape defects the statistic itself must see (both claimed pdfs integrate to 1, so the
// normalisation test cannot): a sampler at 1.1 alpha, and a pdf 5% high on one side of the
// plane of incidence and 5% low on the other. Also at alpha = 0.002, a lobe that on the old
// fixed grid of the sphere fell into one cell.
TEST(Chi2, RejectsShapeDefects) {
  Chi2Options o;
  o.samples = 1 << 17;
  o.significance = 0.01;
  const Vec3<double> wo(std::sin(0.6) * std::cos(0.3), std::sin(0.6) * std::sin(0.3),
                        std::cos(0.6));
  for (double alpha : {0.3, 0.002}) {
    const AnalyticBrdf f(test_support::material(ct(alpha, alpha, "smith_correlated")));
    const AnalyticBrdf wider(
        test_support::material(ct(1.1 * alpha, 1.1 * alpha, "smith_correlated")));
    const Chi2Result good = chi2_test(f, wo, o);
    EXPECT_TRUE(good.passed) << alpha << ": p = " << good.p_value << " " << good.failure;
    EXPECT_GE(good.dof, 500) << alpha;  // the lobe fills many cells
    // below 1 by the visible normals whose reflection falls below the horizon (0.5% here)
    EXPECT_LE(good.pdf_integral, 1.0 + 1e-6);
    EXPECT_GT(good.pdf_integral, 0.99);
    const test_support::SampledFrom too_wide(f, wider);
    const Chi2Result a = chi2_test(too_wide, wo, o);
    EXPECT_FALSE(a.passed) << alpha << ": p = " << a.p_value;
    EXPECT_TRUE(a.failure.empty()) << a.failure;  // rejected by the statistic, not a shortcut
    const test_support::SkewedPdf skewed(f, 0.05);
    const Chi2Result b = chi2_test(skewed, wo, o);
    EXPECT_FALSE(b.passed) << alpha << ": p = " << b.p_value;
    EXPECT_TRUE(b.failure.empty()) << b.failure;
    EXPECT_NEAR(b.pdf_integral, good.pdf_integral, 1e-3);
  }
}

// Every sampler: Beckmann and GGX, each by D-sampling and by visible normals, at alpha 0.3 and
// theta_o 34 deg. Issue 32's surviving mutant, GGX's visible-normal sampler drawing from 1.02
// alpha while its pdf says alpha, passed at the suite's 2^17 samples (the power table: 14 of 20
// seeds for Beckmann); at 2^20 samples every sampler's 1.02 alpha is rejected, by the statistic,
// and the true sampler passes.
TEST(Chi2, EverySamplerRejectsALobeTwoPercentWide) {
  Chi2Options o;
  o.samples = 1 << 20;
  o.significance = 0.01;
  const Vec3<double> wo(std::sin(0.6) * std::cos(0.3), std::sin(0.6) * std::sin(0.3),
                        std::cos(0.6));
  for (const char* d : {"beckmann", "ggx"})
    for (SpecularSampling s : {SpecularSampling::d, SpecularSampling::visible}) {
      const char* how = s == SpecularSampling::d ? "D-sampling" : "visible normals";
      const AnalyticBrdf f(test_support::material(ct(0.3, 0.3, "smith_correlated", d)), s);
      const AnalyticBrdf wider(test_support::material(ct(0.306, 0.306, "smith_correlated", d)), s);
      const Chi2Result good = chi2_test(f, wo, o);
      EXPECT_TRUE(good.passed) << d << ", " << how << ": p = " << good.p_value << " "
                               << good.failure;
      const test_support::SampledFrom bad(f, wider);
      const Chi2Result r = chi2_test(bad, wo, o);
      EXPECT_FALSE(r.passed) << d << ", " << how << ": 1.02 alpha, p = " << r.p_value;
      EXPECT_TRUE(r.failure.empty()) << r.failure;
      std::printf("%s, %s: p = %.3g; sampler at 1.02 alpha: p = %.3g\n", d, how, good.p_value,
                  r.p_value);
    }
}

// Too few cells to test a shape: inconclusive, not a pass.
TEST(Chi2, TooFewCellsIsInconclusive) {
  Chi2Options o;
  o.theta_bins = 2;
  o.phi_bins = 2;
  const AnalyticBrdf f(test_support::material(ct(0.3, 0.3, "smith_correlated")));
  const Chi2Result r = chi2_test(f, {0, 0, 1}, o);
  EXPECT_TRUE(r.inconclusive);
  EXPECT_FALSE(r.passed);
}

}  // namespace
