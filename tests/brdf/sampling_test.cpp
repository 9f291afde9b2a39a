#include <gtest/gtest.h>

#include <random>

#include "brdfkit/brdf/analytic_brdf.hpp"

namespace {

using namespace brdfkit;

Material make(double alpha, Masking masking, Rgb<double> kd) {
  Material m;
  m.name = "s";
  m.params.alpha_x = m.params.alpha_y = alpha;
  m.params.masking = masking;
  m.params.kd = kd;
  m.params.ks = Rgb<double>(0.8);
  update_derived(m.params);
  return m;
}

// sample()'s weight against f cos / pdf with f from the general composition (composed(): d(),
// g1() and F by the textbook formula), not from eval(), which sample() itself calls; within
// 1e-10 relative (eval and the composition differ by 16 eps (1 + kappa) per pair).
TEST(AnalyticBrdfSampling, SampleWeightAndPdfAgreeWithTheCompositionAndPdf) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto s : {SpecularSampling::d, SpecularSampling::visible})
    for (const Rgb<double>& kd : {Rgb<double>(0), Rgb<double>(0.3)}) {
      const AnalyticBrdf f(make(0.2, Masking::smith_correlated, kd), s);
      for (int i = 0; i < 2000; ++i) {
        const double z = u(rng);
        const Vec3<double> wo(std::sqrt(1 - z * z), 0, z);
        const BrdfSample smp = f.sample(wo, {u(rng), u(rng)});
        if (!smp.valid) continue;
        EXPECT_NEAR(smp.pdf, f.pdf(wo, smp.wi), 1e-12 * smp.pdf);
        const Rgb<double> w = f.composed(smp.wi, wo) * (smp.wi.z / smp.pdf);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(smp.weight[c], w[c], 1e-10 * std::max(1.0, w[c]));
      }
    }
}

// sample_direction() (what the Monte Carlo integrators draw) is sample() without its weight:
// the same direction, pdf and validity bit for bit, below the horizon and at grazing included,
// for a lobe, a lobe plus Lambert, and two lobes (which pick the lobe from u.x). sample() is
// built on sample_direction(), so this pins the split (weight 0, validity kept), not the
// distribution: chi2 tests that against pdf(), independently.
TEST(AnalyticBrdfSampling, SampleDirectionIsSampleWithoutItsWeight) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  Material two = make(0.3, Masking::smith_correlated, Rgb<double>(0.2));
  two.lobes.push_back(make(0.05, Masking::smith_correlated, Rgb<double>(0)).params);
  for (const Material& m : {make(0.2, Masking::smith_correlated, Rgb<double>(0)),
                            make(0.5, Masking::v_cavity, Rgb<double>(0.3)), two}) {
    const AnalyticBrdf f(m);
    int valid = 0;
    for (int i = 0; i < 4000; ++i) {
      const double z = i % 10 == 0 ? -u(rng) : i % 10 == 1 ? 1e-4 * u(rng) : u(rng);
      const Vec3<double> wo(std::sqrt(1 - z * z), 0, z);
      const Vec2<double> uv(u(rng), u(rng));
      const BrdfSample a = f.sample(wo, uv), b = f.sample_direction(wo, uv);
      ASSERT_EQ(a.valid, b.valid) << i;
      valid += a.valid;
      if (!a.valid) continue;
      EXPECT_EQ(a.wi.x, b.wi.x);
      EXPECT_EQ(a.wi.y, b.wi.y);
      EXPECT_EQ(a.wi.z, b.wi.z);
      EXPECT_EQ(a.pdf, b.pdf);
      EXPECT_EQ(b.weight.x, 0);
    }
    EXPECT_GT(valid, 2500);  // a tenth below the horizon, some reflected below it
  }
}

TEST(AnalyticBrdfSampling, VisibleNormalWeightIsG2OverG1) {
  // Heitz & d'Eon 2014: with VNDF sampling the weight of the specular lobe is F G2 / G1(wo).
  const AnalyticBrdf f(make(0.3, Masking::smith_separable, Rgb<double>(0)),
                       SpecularSampling::visible);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3<double> wo(std::sin(1.0), 0, std::cos(1.0));
  for (int i = 0; i < 1000; ++i) {
    const BrdfSample smp = f.sample(wo, {u(rng), u(rng)});
    if (!smp.valid) continue;
    const HalfVector<double> g = half_vector(smp.wi, wo);
    const MaterialParams<double>& p = f.material().params;
    const double g1o = smith_g1(wo, g.h, 0.3, 0.3, SmithForm::exact);
    const double g2 = microfacet_g(p, smp.wi, wo, g.h);
    const double F = fresnel_term(p, g.cos_d, g.cos_o).x;
    EXPECT_NEAR(smp.weight.x, 0.8 * F * g2 / g1o, 1e-10);
    EXPECT_LE(smp.weight.x, 0.8 + 1e-12);
  }
}

}  // namespace
