// OpenPBR's F82-tint Fresnel against a reference written from the formula as the issue states
// it, in long double with std::pow and mu_bar = 1/7 computed (not the header's constants):
//   F(mu) = F0 + (1 - F0)(1 - mu)^5 - a mu (1 - mu)^6,
//   a = [F0 + (1 - F0)(1 - mu_bar)^5] (1 - t) / [mu_bar (1 - mu_bar)^6].
#include "brdfkit/fresnel/f82_tint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "brdfkit/fresnel/schlick.hpp"

namespace {

using brdfkit::fresnel_f82_tint;
using brdfkit::Rgb;

long double reference(long double mu, long double f0, long double t) {
  const long double mb = 1.0L / 7.0L;
  const long double a =
      (f0 + (1 - f0) * std::pow(1 - mb, 5.0L)) * (1 - t) / (mb * std::pow(1 - mb, 6.0L));
  return f0 + (1 - f0) * std::pow(1 - mu, 5.0L) - a * mu * std::pow(1 - mu, 6.0L);
}

// The double formula's rounding: its terms, at most about 1 + 1 + a/14 < 3 in size, each carry a
// few roundings; 16 double epsilons of the terms' size bounds it with room (the reference's own
// error is 2^11 times smaller).
double tolerance(double mu, double f0, double t) {
  const long double mb = 1.0L / 7.0L;
  const double a = static_cast<double>((f0 + (1 - f0) * std::pow(1 - mb, 5.0L)) * (1 - t) /
                                       (mb * std::pow(1 - mb, 6.0L)));
  const double size = std::abs(f0) + std::abs(1 - f0) + std::abs(a * mu * std::pow(1 - mu, 6));
  return 16 * std::numeric_limits<double>::epsilon() * size;
}

// Metal-like parameters (three channels each, chosen by hand, not measured) and two edge cases: t =
// 1 (Schlick) and a low tint (0.2) at a high f0. (t = 0 gives F(1/7) = 0, where F crosses below 0.)
struct Case {
  const char* name;
  Rgb<double> f0, tint;
};
const Case kCases[] = {{"gold-like", {0.944, 0.776, 0.373}, {0.986, 0.961, 0.896}},
                       {"aluminium-like", {0.913, 0.922, 0.924}, {0.957, 0.969, 0.978}},
                       {"copper-like", {0.955, 0.638, 0.538}, {0.998, 0.94, 0.91}},
                       {"tint 1 (Schlick)", {0.04, 0.5, 0.9}, {1, 1, 1}},
                       {"tint 0.2", {0.9, 0.95, 0.99}, {0.2, 0.2, 0.2}}};

// 64 cosines per channel (both ends, mu_bar and 61 between): every channel of every case
// within its rounding tolerance; the three-channel form is the one-channel form, bit for bit.
TEST(FresnelF82Tint, MatchesTheFormulaAt64CosinesPerChannel) {
  for (const Case& k : kCases)
    for (int j = 0; j < 64; ++j) {
      const double mu = j == 63 ? 1.0 / 7.0 : j / 62.0;
      const Rgb<double> f = fresnel_f82_tint(mu, k.f0, k.tint);
      for (int c = 0; c < 3; ++c) {
        const double want = static_cast<double>(reference(mu, k.f0[c], k.tint[c]));
        EXPECT_NEAR(fresnel_f82_tint(mu, k.f0[c], k.tint[c]), want,
                    tolerance(mu, k.f0[c], k.tint[c]))
            << k.name << " channel " << c << " mu " << mu;
        EXPECT_EQ(f[c], fresnel_f82_tint(mu, k.f0[c], k.tint[c])) << k.name;
      }
    }
}

// What the tint means: F(1) = f0, F(1/7) = t x Schlick's F(1/7), F(0) = 1; t = 1 is Schlick.
TEST(FresnelF82Tint, HitsF0AtNormalIncidenceAndTheTintAtMuBar) {
  for (const Case& k : kCases)
    for (int c = 0; c < 3; ++c) {
      const double f0 = k.f0[c], t = k.tint[c], mb = 1.0 / 7.0;
      EXPECT_NEAR(fresnel_f82_tint(1.0, f0, t), f0, 1e-16) << k.name;
      EXPECT_NEAR(fresnel_f82_tint(0.0, f0, t), 1.0, 4e-16) << k.name;
      EXPECT_NEAR(fresnel_f82_tint(mb, f0, t), t * brdfkit::fresnel_schlick(mb, f0),
                  tolerance(mb, f0, t))
          << k.name;
      if (t == 1) {
        for (int j = 0; j <= 50; ++j)
          EXPECT_NEAR(fresnel_f82_tint(j / 50.0, f0, t), brdfkit::fresnel_schlick(j / 50.0, f0),
                      4e-16);
      }
    }
}

// The test's power: the formula with mu_bar = 1/6, or with the tint term's sign flipped, is
// rejected by more than 1e3 tolerances somewhere on the 64 cosines, for every metal case.
TEST(FresnelF82Tint, TheReferenceRejectsAWrongMuBarAndAFlippedSign) {
  auto worst = [](auto formula, const Case& k) {
    double w = 0;
    for (int j = 0; j < 63; ++j) {
      const double mu = j / 62.0;
      for (int c = 0; c < 3; ++c)
        w = std::max(w, std::abs(formula(mu, k.f0[c], k.tint[c]) -
                                 static_cast<double>(reference(mu, k.f0[c], k.tint[c]))) /
                            tolerance(mu, k.f0[c], k.tint[c]));
    }
    return w;
  };
  const auto wrong_mu = [](double mu, double f0, double t) {
    const double mb = 1.0 / 6.0;
    const double a = (f0 + (1 - f0) * std::pow(1 - mb, 5)) * (1 - t) / (mb * std::pow(1 - mb, 6));
    return f0 + (1 - f0) * std::pow(1 - mu, 5) - a * mu * std::pow(1 - mu, 6);
  };
  const auto flipped = [](double mu, double f0, double t) {
    return 2 * brdfkit::fresnel_schlick(mu, f0) - fresnel_f82_tint(mu, f0, t);
  };
  for (const Case& k : kCases) {
    if (k.tint == Rgb<double>(1)) continue;  // no tint term to get wrong
    EXPECT_GT(worst(wrong_mu, k), 1e3) << k.name;
    EXPECT_GT(worst(flipped, k), 1e3) << k.name;
  }
}

// A pair whose curve leaves [0, 1] is refused, with the cosine where it does; every case above
// is accepted.
TEST(FresnelF82Tint, RefusesACurveOutsideZeroToOne) {
  std::string why;
  for (const Case& k : kCases) EXPECT_TRUE(brdfkit::f82_tint_curve_valid(k.f0, k.tint, why));
  // f0 0 and tint 0: F = (1 - mu)^5 [1 - mu (1 - mu) / (mu_bar (1 - mu_bar))] < 0 near mu = 1/2
  EXPECT_FALSE(
      brdfkit::f82_tint_curve_valid(Rgb<double>(0.9, 0.0, 0.9), Rgb<double>(1, 0, 1), why));
  EXPECT_NE(why.find("below 0"), std::string::npos) << why;
  EXPECT_NE(why.find("channel g"), std::string::npos) << why;
  EXPECT_LT(fresnel_f82_tint(0.5, 0.0, 0.0), 0.0);
  // f0 0.9 and tint 1.1: F peaks at 1.048 near grazing
  EXPECT_FALSE(brdfkit::f82_tint_curve_valid(Rgb<double>(0.9), Rgb<double>(1, 1, 1.1), why));
  EXPECT_NE(why.find("above 1"), std::string::npos) << why;
  EXPECT_NE(why.find("channel b"), std::string::npos) << why;
  // the CIE-integrated gold's green (brdfkit metals): a tint just above 1 that stays a reflectance
  EXPECT_TRUE(brdfkit::f82_tint_curve_valid(Rgb<double>(0.73), Rgb<double>(1.004), why));
}

}  // namespace
