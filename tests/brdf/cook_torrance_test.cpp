#include "brdfkit/brdf/cook_torrance.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace {

using namespace brdfkit;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

MaterialParams<double> variant(int v) {  // v in [0, 96): 48-95 are GGX
  const bool ggx = v >= 48;
  const int i = v % 48;
  MaterialParams<double> p;
  p.kd = {0.2, 0.3, 0.1};
  p.ks = {0.9, 0.8, 1.0};
  p.distribution = ggx     ? Distribution::ggx
                   : i % 2 ? Distribution::gaussian
                           : Distribution::beckmann;
  p.masking = static_cast<Masking>((i / 2) % 3);
  p.smith_form = (i / 6) % 2 && !ggx ? SmithForm::rational : SmithForm::exact;
  p.fresnel = static_cast<FresnelType>((i / 12) % 4);
  p.eta = {1.5, 1.6, 1.7};
  if (p.fresnel == FresnelType::conductor) p.eta = {0.2, 0.43, 1.33}, p.k = {3.2, 2.46, 1.87};
  p.f0 = {0.04, 0.5, 0.9};
  p.alpha_x = p.alpha_y = 0.25;
  update_derived(p);
  return p;
}
constexpr int kVariants = 96;

TEST(CookTorrance, MatchesAHandEvaluation) {
  // Beckmann + V-cavity + exact dielectric, evaluated here from the printed formulas.
  MaterialParams<double> p;
  p.masking = Masking::v_cavity;
  p.alpha_x = p.alpha_y = 0.3;
  p.eta = Rgb<double>(1.5);
  p.kd = Rgb<double>(0.25);
  p.ks = Rgb<double>(0.75);
  const Vec3<double> wi = dir(0.5, 0.1), wo = dir(0.8, 2.9);
  Vec3<double> h = wi + wo;
  h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
  const double ct = h.z, tan2 = (1 - ct * ct) / (ct * ct), a2 = 0.09;
  const double D = std::exp(-tan2 / a2) / (M_PI * a2 * ct * ct * ct * ct);
  const double vh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
  const double G = std::min({1.0, 2 * ct * wo.z / vh, 2 * ct * wi.z / vh});
  const double c = vh, g = std::sqrt(1.5 * 1.5 - 1 + c * c);
  const double F = 0.5 * std::pow((g - c) / (g + c), 2) *
                   (1 + std::pow((c * (g + c) - 1) / (c * (g - c) + 1), 2));
  const double f = 0.25 / M_PI + 0.75 * D * G * F / (4 * wi.z * wo.z);
  const Terms<double> t = material_terms(p, wi, wo);
  EXPECT_NEAR(t.d, D, 1e-12 * D);
  EXPECT_NEAR(t.g, G, 1e-14);
  EXPECT_NEAR(t.fresnel.x, F, 1e-14);
  EXPECT_NEAR(t.f.x, f, 1e-12 * f);
}

TEST(CookTorrance, CourseNotesPiDenominatorIsFourOverPiBrighter) {
  MaterialParams<double> four = variant(0), pi = variant(0);
  four.kd = pi.kd = Rgb<double>(0);
  pi.denominator = Denominator::pi;
  const Vec3<double> wi = dir(0.3, 0), wo = dir(0.4, 3);
  EXPECT_NEAR(eval_material(pi, wi, wo).x / eval_material(four, wi, wo).x, 4 / M_PI, 1e-14);
}

RC_GTEST_PROP(CookTorrance, HelmholtzReciprocity, ()) {
  const int i = *rc::gen::inRange(0, kVariants);
  const MaterialParams<double> p = variant(i);
  const Vec3<double> wi = dir(*rc::gen::inRange(0, 15700) / 1e4, *rc::gen::inRange(0, 62831) / 1e4);
  const Vec3<double> wo = dir(*rc::gen::inRange(0, 15700) / 1e4, *rc::gen::inRange(0, 62831) / 1e4);
  const Rgb<double> a = eval_material(p, wi, wo), b = eval_material(p, wo, wi);
  for (int c = 0; c < 3; ++c)
    RC_ASSERT(std::abs(a[c] - b[c]) <= 1e-12 * std::max(1e-3, std::abs(a[c])));
}

TEST(CookTorrance, CourseNotesSchlickAtNDotWoIsNotReciprocal) {
  MaterialParams<double> p = variant(0);
  p.fresnel = FresnelType::schlick;
  p.schlick_cosine = SchlickCosine::n_dot_wo;
  const Vec3<double> wi = dir(1.3, 0), wo = dir(0.2, 3);
  const double a = eval_material(p, wi, wo).x, b = eval_material(p, wo, wi).x;
  EXPECT_GT(std::abs(a - b) / a, 0.01);
}

RC_GTEST_PROP(CookTorrance, NonNegativeAndZeroBelowTheHorizon, ()) {
  const MaterialParams<double> p = variant(*rc::gen::inRange(0, kVariants));
  const double zi = *rc::gen::inRange(-1000, 1001) / 1000.0,
               zo = *rc::gen::inRange(-1000, 1001) / 1000.0;
  const Vec3<double> wi(std::sqrt(1 - zi * zi), 0, zi),
      wo(-0.6 * std::sqrt(1 - zo * zo), 0.8 * std::sqrt(1 - zo * zo), zo);
  const Rgb<double> f = eval_material(p, wi, wo);
  for (int c = 0; c < 3; ++c) {
    RC_ASSERT(std::isfinite(f[c]));
    RC_ASSERT(f[c] >= 0.0);
    if (zi <= 0 || zo <= 0) RC_ASSERT(f[c] == 0.0);
  }
}

}  // namespace
