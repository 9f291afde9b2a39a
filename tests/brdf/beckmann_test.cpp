#include "brdfkit/brdf/beckmann.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "brdfkit/brdf/smith.hpp"
#include "reference.hpp"

namespace {

using brdfkit::Vec2;
using brdfkit::Vec3;
using brdfkit::test_support::hemisphere_integral;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

TEST(BeckmannD, ValueAtNormalIsOneOverPiAlphaXAlphaY) {
  for (double ax : {0.01, 0.3, 2.0})
    for (double ay : {0.05, 0.3})
      EXPECT_NEAR(brdfkit::beckmann_d(Vec3<double>(0, 0, 1), ax, ay), 1 / (M_PI * ax * ay),
                  1e-12 / (ax * ay));
}

TEST(BeckmannD, ProjectedAreaIsOne) {
  const std::pair<double, double> alphas[] = {{0.01, 0.01}, {0.05, 0.05}, {0.1, 0.1},
                                              {0.3, 0.3},   {0.5, 0.5},   {1, 1},
                                              {2, 2},       {0.3, 0.05},  {0.02, 0.2}};
  for (auto [ax, ay] : alphas) {
    const double a = std::min(ax, ay);
    const double integral = hemisphere_integral(
        [&](double t, double p) { return brdfkit::beckmann_d(dir(t, p), ax, ay) * std::cos(t); },
        1e-9, {a / 4, a / 2, a, 2 * a, 4 * a, 8 * a});
    EXPECT_NEAR(integral, 1.0, 1e-7) << ax << " " << ay;
  }
}

TEST(BeckmannLambda, SatisfiesTheProjectedAreaIdentity) {
  // Heitz 2014, eq. 7: integral <wo, m> D(m) dm = cos(theta_o) (1 + Lambda(wo)), checked by
  // integrating D directly, without using the Lambda formula.
  for (double alpha : {0.1, 0.3, 1.0})
    for (double mu : {0.9, 0.5, 0.2, 0.05}) {
      const Vec3<double> wo(std::sqrt(1 - mu * mu), 0, mu);
      const double lhs = hemisphere_integral(
          [&](double t, double p) {
            const Vec3<double> m = dir(t, p);
            const double om = std::max(0.0, wo.x * m.x + wo.y * m.y + wo.z * m.z);
            return om * brdfkit::beckmann_d(m, alpha, alpha);
          },
          1e-10, {alpha / 2, alpha, 2 * alpha, 4 * alpha});
      const double lambda = brdfkit::beckmann_lambda(wo, alpha, alpha);
      EXPECT_NEAR(lhs, mu * (1 + lambda), 2e-8) << alpha << " " << mu;
    }
}

TEST(BeckmannLambda, ErfcFormKeepsRelativeAccuracyInTheTail) {
  // Reference in long double with the same closed form (the cancellation is in erf - 1).
  for (double a : {0.5, 1.0, 2.0, 3.0, 4.0, 5.0}) {
    const long double al = a;
    const long double ref =
        0.5L *
        (std::exp(-al * al) / (al * std::sqrt(static_cast<long double>(M_PI))) - std::erfc(al));
    EXPECT_NEAR(brdfkit::beckmann_lambda_exact_a(a), static_cast<double>(ref),
                1e-11 * static_cast<double>(ref))
        << a;
    if (a <= 3.0) {  // float keeps ~5 digits of Lambda up to a = 3
      EXPECT_NEAR(brdfkit::beckmann_lambda_exact_a(static_cast<float>(a)), static_cast<double>(ref),
                  2e-5 * static_cast<double>(ref))
          << a;
    }
  }
  EXPECT_EQ(brdfkit::beckmann_lambda_exact_a(20.0), 0.0);
}

TEST(BeckmannLambda, FloatFormIsTheExactLambdaToFloatPrecision) {
  // Float's exact Lambda, exp(-a^2) P(a) / (2 sqrt(pi) a Q(a)), against the closed form in long
  // double at the same float a (the reference's cancellation costs it ~2 a^2 of its 1e-19).
  // Bound, relative, u = 2^-24: the fit of h, 4.6e-8 with float coefficients, plus the
  // roundings: a^2 u from a^2's rounding inside exp (Lambda's condition in the exponent), 3 u
  // for exp_nonpositive, 4 and 6 u for the Horner steps of P and Q (positive terms: no
  // cancellation), 4 u for the three products and the division.
  const auto ref_lambda = [](float af) {
    const long double al = af;
    return 0.5L *
           (std::exp(-al * al) / (al * std::sqrt(static_cast<long double>(M_PI))) - std::erfc(al));
  };
  const double u = std::ldexp(1.0, -24);
  double worst = 0;  // error / bound
  for (double a = 1e-6; a <= 8.0; a *= 1.002) {
    const float af = static_cast<float>(a);
    const double ref = static_cast<double>(ref_lambda(af));
    const double got = brdfkit::beckmann_lambda_exact_a(af);
    const double bound = 4.6e-8 + (static_cast<double>(af) * af + 17) * u;
    const double err = std::abs(got - ref) / ref;
    EXPECT_LE(err, bound) << "a " << af;
    worst = std::max(worst, err / bound);
  }
  std::cout << "float exact Lambda: worst error / bound " << worst << "\n";
  // beyond a = 8 float's Lambda is 0: what it drops, < 5e-32, is nothing beside G's 1
  for (float af : {8.001f, 8.5f, 9.5f, 30.0f}) {
    EXPECT_EQ(brdfkit::beckmann_lambda_exact_a(af), 0.0f);
    EXPECT_LT(static_cast<double>(ref_lambda(af)), 5e-32);
  }
  // the direction form is the same function of beckmann_smith_a's a
  for (double t : {0.01, 0.4, 1.2, 1.5707}) {
    const Vec3<float> w(std::sin(static_cast<float>(t)), 0, std::cos(static_cast<float>(t)));
    const brdfkit::LambdaRatio<float> r = brdfkit::beckmann_lambda_exact_ratio(w, 0.3f, 0.3f);
    EXPECT_EQ(r.num / r.den,
              brdfkit::beckmann_lambda_exact_a(brdfkit::beckmann_smith_a(w, 0.3f, 0.3f)));
  }
  // along the normal (a = FLT_MAX) Lambda is 0; on and below the horizon (beckmann_smith_a's
  // floor, a = 1e-30) the ratio is {1, 0}, G1 = 0, and Lambda itself FLT_MAX
  const brdfkit::LambdaRatio<float> n =
      brdfkit::beckmann_lambda_exact_ratio(Vec3<float>(0, 0, 1), 0.3f, 0.3f);
  EXPECT_EQ(n.num, 0.0f);
  EXPECT_GT(n.den, 0.0f);
  for (const Vec3<float>& w : {Vec3<float>(1, 0, 0), Vec3<float>(0.8f, 0, -0.6f)}) {
    const brdfkit::LambdaRatio<float> g = brdfkit::beckmann_lambda_exact_ratio(w, 0.3f, 0.3f);
    EXPECT_EQ(g.num, 1.0f);
    EXPECT_EQ(g.den, 0.0f);
  }
  EXPECT_EQ(brdfkit::beckmann_lambda_exact_a(1e-30f), std::numeric_limits<float>::max());
}

TEST(BeckmannLambda, RationalG1WithinWaltersBound) {
  // Walter et al. 2007 state the rational G1 is within 0.35% of the exact one.
  double worst = 0;
  for (double a = 1e-3; a < 10; a *= 1.001) {
    const double ge = 1 / (1 + brdfkit::beckmann_lambda_exact_a(a));
    const double gr = 1 / (1 + brdfkit::beckmann_lambda_rational_a(a));
    worst = std::max(worst, std::abs(gr - ge) / ge);
    EXPECT_LE(gr, 1.0);
  }
  EXPECT_LT(worst, 0.0035);
}

// Solid-angle density of a warp u -> h by finite differences: 1 / |dh/du1 x dh/du2|.
template <class Warp>
double numerical_density(Warp&& warp, const Vec2<double>& u) {
  const double e = 1e-6;
  const Vec3<double> a = warp({u.x + e, u.y}), b = warp({u.x - e, u.y});
  const Vec3<double> c = warp({u.x, u.y + e}), d = warp({u.x, u.y - e});
  const Vec3<double> du = (a - b) / (2 * e), dv = (c - d) / (2 * e);
  const Vec3<double> n(du.y * dv.z - du.z * dv.y, du.z * dv.x - du.x * dv.z,
                       du.x * dv.y - du.y * dv.x);
  return 1 / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
}

TEST(BeckmannSampling, DSamplingDensityIsDTimesCosine) {
  for (auto [ax, ay] : {std::pair{0.3, 0.3}, std::pair{0.3, 0.08}, std::pair{1.2, 0.7}})
    for (double u1 : {0.1, 0.5, 0.9})
      for (double u2 : {0.05, 0.3, 0.77}) {
        auto warp = [&](const Vec2<double>& u) { return brdfkit::sample_beckmann_d(u, ax, ay); };
        const Vec3<double> h = warp({u1, u2});
        const double pdf = brdfkit::beckmann_d(h, ax, ay) * h.z;
        EXPECT_NEAR(numerical_density(warp, {u1, u2}), pdf, 1e-5 * pdf) << ax << " " << ay;
      }
}

TEST(BeckmannSampling, VisibleNormalDensityIsTheVisibleNormalDistribution) {
  for (auto [ax, ay] : {std::pair{0.3, 0.3}, std::pair{0.5, 0.1}})
    for (double theta_o : {0.0, 0.4, 1.2, 1.5}) {
      const Vec3<double> wo = dir(theta_o, 0.6);
      for (double u1 : {0.1, 0.5, 0.9})
        for (double u2 : {0.2, 0.6}) {
          auto warp = [&](const Vec2<double>& u) {
            return brdfkit::sample_beckmann_visible(wo, u, ax, ay);
          };
          const Vec3<double> h = warp({u1, u2});
          const double oh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
          const double pdf = brdfkit::smith_g1(wo, h, ax, ay, brdfkit::SmithForm::exact) * oh *
                             brdfkit::beckmann_d(h, ax, ay) / wo.z;
          EXPECT_NEAR(numerical_density(warp, {u1, u2}), pdf, 2e-4 * pdf) << theta_o;
        }
    }
}

}  // namespace
