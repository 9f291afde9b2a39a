// Numerical stability: extreme alpha, grazing and exactly-zero cosines, eta -> 1, total
// internal reflection, directions below the horizon. Nothing may be NaN, Inf or negative, in
// float or double; and the table of float-versus-double agreement per term is printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace {

using namespace brdfkit;

std::vector<Vec3<float>> stress_directions() {
  std::vector<Vec3<float>> d;
  for (double z : {1.0, 0.9999999, 0.7, 0.3, 1e-2, 1e-4, 1e-6, 1e-8, 0.0, -1e-8, -0.3, -1.0})
    for (double phi : {0.0, 0.9, 2.5, 4.0}) {
      const double r = std::sqrt(std::max(0.0, 1 - z * z));
      d.push_back({static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                   static_cast<float>(z)});
    }
  return d;
}

std::vector<MaterialParams<double>> stress_materials() {
  std::vector<MaterialParams<double>> out;
  for (double alpha : {1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0})
    for (auto dist : {Distribution::beckmann, Distribution::gaussian, Distribution::ggx})
      for (auto mask : {Masking::v_cavity, Masking::smith_separable, Masking::smith_correlated})
        for (auto form : {SmithForm::exact, SmithForm::rational})
          for (int f = 0; f < 7; ++f) {
            if (dist == Distribution::ggx && form == SmithForm::rational) continue;  // no such form
            MaterialParams<double> p;
            p.alpha_x = p.alpha_y = alpha;
            if (dist != Distribution::gaussian && f == 6) p.alpha_y = std::max(1e-4, alpha / 7);
            p.distribution = dist;
            p.masking = mask;
            p.smith_form = form;
            p.kd = Rgb<double>(0.1);
            switch (f) {
              case 0:
                p.fresnel = FresnelType::dielectric;
                p.eta = Rgb<double>(1.0);
                break;
              case 1:
                p.fresnel = FresnelType::dielectric;
                p.eta = Rgb<double>(1 + 1e-7);
                break;
              case 2:
                p.fresnel = FresnelType::dielectric;
                p.eta = Rgb<double>(1 / 1.5);
                break;  // TIR
              case 3:
                p.fresnel = FresnelType::conductor;
                p.eta = {0.05, 1.0, 3.0};
                p.k = {4.0, 0.0, 3.3};
                break;
              case 4:
                p.fresnel = FresnelType::schlick;
                p.schlick_cosine = SchlickCosine::n_dot_wo;
                break;
              default:
                p.fresnel = FresnelType::dielectric;
                p.eta = Rgb<double>(1.5);
                break;
            }
            if (dist == Distribution::gaussian) p.alpha_y = p.alpha_x;
            update_derived(p);
            out.push_back(p);
          }
  return out;
}

double rel(double a, double b, double floor) {
  return std::abs(a - b) / std::max({std::abs(b), floor});
}

TEST(Stress, NoNanInfOrNegativeAnywhereInFloatOrDouble) {
  const auto dirs = stress_directions();
  std::size_t n = 0;
  for (const auto& pd : stress_materials()) {
    const MaterialParams<float> pf = cast_params<float>(pd);
    for (const auto& wi : dirs)
      for (const auto& wo : dirs) {
        const Terms<float> tf = material_terms(pf, wi, wo);
        const Terms<double> td = material_terms(pd, Vec3<double>(wi), Vec3<double>(wo));
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(tf.f[c]) && tf.f[c] >= 0)
              << "float alpha " << pd.alpha_x << " wi.z " << wi.z << " wo.z " << wo.z;
          ASSERT_TRUE(std::isfinite(td.f[c]) && td.f[c] >= 0)
              << "double alpha " << pd.alpha_x << " wi.z " << wi.z << " wo.z " << wo.z;
          if (wi.z <= 0 || wo.z <= 0) {
            ASSERT_EQ(td.f[c], 0.0);
          }
        }
        ASSERT_TRUE(std::isfinite(tf.d) && std::isfinite(tf.g));
        ++n;
      }
  }
  EXPECT_GT(n, 100000u);
}

TEST(Stress, FloatAgreesWithDoublePerTerm) {
  // Relative agreement at identical (float) inputs, over pairs both above the horizon with
  // cosines >= 1e-4; D compared where it is above 1e-20 of its peak.
  const auto dirs = stress_directions();
  double worst[4] = {0, 0, 0, 0};
  for (const auto& p : stress_materials()) {
    const MaterialParams<float> pf = cast_params<float>(p);
    // the double reference at the float parameters: eta = 1 + 1e-7 is not a float, and GGX's long
    // tail lights the grazing pairs where that difference in F shows in f
    const MaterialParams<double> pd = cast_params<double>(pf);
    const double peak = 1 / (M_PI * pd.alpha_x * pd.alpha_y);
    for (const auto& wi : dirs)
      for (const auto& wo : dirs) {
        if (wi.z < 1e-4f || wo.z < 1e-4f) continue;
        const Terms<float> tf = material_terms(pf, wi, wo);
        const Terms<double> td = material_terms(pd, Vec3<double>(wi), Vec3<double>(wo));
        if (td.d > 1e-20 * peak) worst[0] = std::max(worst[0], rel(tf.d, td.d, 0));
        worst[1] = std::max(worst[1], rel(tf.g, td.g, 1e-3));
        worst[2] = std::max(worst[2], rel(tf.fresnel.x, td.fresnel.x, 1e-3));
        if (td.d > 1e-20 * peak) worst[3] = std::max(worst[3], rel(tf.f.x, td.f.x, 1e-6));
      }
  }
  std::printf("\nfloat vs double, max relative difference over the stress grid\n");
  std::printf("  term  max rel\n  D     %.3g\n  G     %.3g\n  F     %.3g\n  f     %.3g\n", worst[0],
              worst[1], worst[2], worst[3]);
  EXPECT_LT(worst[0], 2e-4);  // D = exp(-e): relative error ~ e * 1e-7 with e up to 80
  EXPECT_LT(worst[1], 1e-5);
  EXPECT_LT(worst[2], 1e-5);
  EXPECT_LT(worst[3], 2e-4);
}

TEST(Stress, TanSquaredFromComponentsNotFromOneMinusCosSquared) {
  // At alpha = 0.01 near the peak, (1 - cos^2) / cos^2 in float costs ~2e-3 relative in D; the
  // component form used by beckmann_d keeps float within 1e-5 of double.
  const float alpha = 0.01f;
  double worst_ours = 0, worst_naive = 0;
  for (double t = 1e-3; t < 0.03; t += 1e-4) {
    const Vec3<float> h(static_cast<float>(std::sin(t)), 0.0f, static_cast<float>(std::cos(t)));
    const double ref = beckmann_d(Vec3<double>(h), double(alpha), double(alpha));
    const float ours = beckmann_d(h, alpha, alpha);
    const float c2 = h.z * h.z, tan2 = (1.0f - c2) / c2;
    const float naive = std::exp(-tan2 / (alpha * alpha)) / (float(M_PI) * alpha * alpha * c2 * c2);
    worst_ours = std::max(worst_ours, rel(ours, ref, 0));
    worst_naive = std::max(worst_naive, rel(naive, ref, 0));
  }
  EXPECT_LT(worst_ours, 1e-5);
  EXPECT_GT(worst_naive, 1e-4);
  std::printf("D at alpha = 0.01 in float: component form %.2g, 1 - cos^2 form %.2g\n", worst_ours,
              worst_naive);
}

}  // namespace
