#include "brdfkit/fresnel/dielectric.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <complex>

namespace {

using brdfkit::fresnel_dielectric;
using brdfkit::fresnel_dielectric_sin_tan;

// Independent reference: Snell's law and the Fresnel amplitude coefficients, long double.
long double reference(long double cos_i, long double eta) {
  if (cos_i < 0) {
    cos_i = -cos_i;
    eta = 1 / eta;
  }
  const long double sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1;
  const long double cos_t = std::sqrt(1 - sin2_t);
  const long double rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const long double rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return (rs * rs + rp * rp) / 2;
}

double deg(double d) {
  return d * M_PI / 180;
}

TEST(FresnelDielectric, MatchesAmplitudeFormulasFromBothSides) {
  for (double eta : {1.5, 1 / 1.5, 1.33, 2.4, 1.05, 0.5, 3.0})
    for (int i = 0; i <= 2000; ++i) {
      const double c = i / 2000.0;
      for (double s : {1.0, -1.0}) {
        const double ref = static_cast<double>(reference(s * c, eta));
        EXPECT_NEAR(fresnel_dielectric(s * c, eta), ref, 2e-15 + 1e-13 * ref)
            << "eta " << eta << " cos " << s * c;
      }
    }
}

TEST(FresnelDielectric, CourseNotesSinTanFormAgreesWithCosineForm) {
  for (double eta : {1.5, 1 / 1.5, 1.33, 2.4, 1.01})
    for (int i = 0; i <= 1000; ++i) {
      const double c = i / 1000.0;
      for (double s : {1.0, -1.0}) {
        const double a = fresnel_dielectric(s * c, eta), b = fresnel_dielectric_sin_tan(s * c, eta);
        EXPECT_NEAR(a, b, 1e-12) << "eta " << eta << " cos " << s * c;
      }
    }
}

TEST(FresnelDielectric, GlassFromAir) {
  const double eta = 1.5;
  EXPECT_DOUBLE_EQ(fresnel_dielectric(1.0, eta), 0.04);
  // 45 deg: HyperPhysics amplitudes rs = -0.30334, rp = 0.09201 (5 digits).
  EXPECT_NEAR(fresnel_dielectric(std::cos(deg(45)), eta),
              (0.30334 * 0.30334 + 0.09201 * 0.09201) / 2, 2e-5);
  // Brewster angle tan(theta_B) = eta: rp = 0 and rs = (1 - eta^2) / (1 + eta^2).
  const double cb = std::cos(std::atan(eta));
  const double rs = (1 - eta * eta) / (1 + eta * eta);
  EXPECT_NEAR(fresnel_dielectric(cb, eta), rs * rs / 2, 1e-15);
  EXPECT_DOUBLE_EQ(fresnel_dielectric(0.0, eta), 1.0);
}

TEST(FresnelDielectric, GlassFromInsideHasTotalInternalReflection) {
  const double eta = 1.5, critical = std::asin(1 / eta);  // 41.8103 deg
  EXPECT_NEAR(critical * 180 / M_PI, 41.8103, 1e-4);
  EXPECT_DOUBLE_EQ(fresnel_dielectric(-1.0, eta), 0.04);
  // Mitsuba's test value at 10 deg inside: (0.190468^2 + 0.209494^2) / 2.
  EXPECT_NEAR(fresnel_dielectric(-std::cos(deg(10)), eta),
              (0.190468 * 0.190468 + 0.209494 * 0.209494) / 2, 1e-6);
  EXPECT_LT(fresnel_dielectric(-std::cos(critical - 1e-6), eta), 1.0);
  EXPECT_GT(fresnel_dielectric(-std::cos(critical - 1e-6), eta), 0.99);
  for (double t = critical + 1e-9; t < M_PI / 2; t += 0.01)
    EXPECT_EQ(fresnel_dielectric(-std::cos(t), eta), 1.0) << t;
}

TEST(FresnelDielectric, StableAsEtaApproachesOne) {
  // F ~ ((eta - 1) / 2)^2 near normal incidence: the g-form keeps full relative accuracy.
  for (double d : {1e-2, 1e-4, 1e-6, 1e-8})
    for (double c : {1.0, 0.7, 0.2, 0.01}) {
      const double eta = 1 + d;  // the reference sees the same (rounded) eta
      const double ref = static_cast<double>(reference(c, static_cast<long double>(eta)));
      EXPECT_NEAR(fresnel_dielectric(c, eta), ref, 1e-9 * ref + 1e-300) << d << " " << c;
    }
  EXPECT_EQ(fresnel_dielectric(0.3, 1.0), 0.0);
  EXPECT_EQ(fresnel_dielectric(0.0, 1.0), 0.0);  // no interface, even at grazing
}

TEST(FresnelDielectric, FloatAgreesWithDouble) {
  for (double eta : {1.5, 1 / 1.5, 1.33})
    for (int i = -1000; i <= 1000; ++i) {
      const double c = i / 1000.0;
      const double d = fresnel_dielectric(c, eta);
      const float f = fresnel_dielectric(static_cast<float>(c), static_cast<float>(eta));
      // float inputs are rounded; near the critical angle the slope is steep, so compare at
      // the float input
      const double d_at_f = fresnel_dielectric(static_cast<double>(static_cast<float>(c)),
                                               static_cast<double>(static_cast<float>(eta)));
      EXPECT_NEAR(f, d_at_f, 1e-6 + 1e-5 * d) << eta << " " << c;
    }
}

// The one-division form keeps its products below eta^4: in float it stays a reflectance up to
// a relative index of 1e9, seen from outside (eta) and from inside (1 / eta, c < 0); F over
// s^4 u^2 was NaN from ~1e5 on (its product reached eta^8). (A relative index far below 1 at
// normal incidence is another matter: g^2 = eta^2 - 1 + c^2 cancels in float.)
TEST(FresnelDielectric, FloatStaysAReflectanceUpToEtaOneBillion) {
  for (float eta : {10.0f, 1e3f, 1e5f, 1e7f, 1e9f})
    for (float c : {1.0f, 0.3f, 1e-3f, 1e-7f, -1.0f, -0.3f, -1e-3f}) {
      const float e = c > 0 ? eta : 1 / eta;  // the index the light meets is eta either way
      const float f = fresnel_dielectric(c, e);
      EXPECT_TRUE(f >= 0 && f <= 1) << e << " " << c << ": " << f;
      EXPECT_NEAR(f, fresnel_dielectric(static_cast<double>(c), static_cast<double>(e)), 2e-6)
          << e << " " << c;
    }
}

RC_GTEST_PROP(FresnelDielectric, IsAReflectance, ()) {
  const double c = *rc::gen::inRange(-1000000, 1000001) / 1e6;
  const double eta = 0.2 + *rc::gen::inRange(0, 1000000) / 1e6 * 4.8;
  const double f = fresnel_dielectric(c, eta);
  RC_ASSERT(f >= 0.0);
  RC_ASSERT(f <= 1.0);
}

}  // namespace
