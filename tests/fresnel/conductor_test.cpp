#include "brdfkit/fresnel/conductor.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <string>

#include "brdfkit/fresnel/dielectric.hpp"
#include "brdfkit/fresnel/nk_table.hpp"
#include "test_paths.hpp"

namespace {

using brdfkit::fresnel_conductor;

// Independent reference: the Fresnel amplitudes with a complex refractive index.
double reference(double cos_i, double n, double k) {
  using C = std::complex<long double>;
  const C eta(n, k);
  const long double c = cos_i, s2 = 1 - c * c;
  const C cos_t = std::sqrt(C(1) - s2 / (eta * eta));
  const C rs = (C(c) - eta * cos_t) / (C(c) + eta * cos_t);
  const C rp = (eta * C(c) - cos_t) / (eta * C(c) + cos_t);
  return static_cast<double>((std::norm(rs) + std::norm(rp)) / 2);
}

const char* kMetals[] = {"Au_Johnson", "Ag_Johnson", "Cu_Johnson", "Cr_Johnson", "Fe_Johnson",
                         "Ni_Johnson", "Ti_Johnson", "Al_Rakic",   "Al_McPeak"};

std::string nk_path(const std::string& name) {
  return std::string(BRDFKIT_DATA_DIR) + "/nk/" + name + ".yml";
}

TEST(FresnelConductor, MatchesComplexReferenceForMeasuredMetals) {
  for (const char* metal : kMetals) {
    const auto table = brdfkit::read_nk_table(nk_path(metal));
    for (double lambda = 400; lambda <= 700; lambda += 25) {
      const brdfkit::NkSample s = brdfkit::nk_at(table, lambda);
      for (int i = 0; i <= 900; ++i) {
        const double c = std::cos(i / 10.0 * M_PI / 180);
        const double ref = reference(c, s.n, s.k);
        EXPECT_NEAR(fresnel_conductor(c, s.n, s.k), ref, 1e-13)
            << metal << " " << lambda << " nm, " << i / 10.0 << " deg";
      }
    }
  }
}

TEST(FresnelConductor, NormalIncidenceClosedForm) {
  for (const char* metal : kMetals) {
    const auto table = brdfkit::read_nk_table(nk_path(metal));
    const brdfkit::NkSample s = brdfkit::nk_at(table, 550);
    EXPECT_NEAR(fresnel_conductor(1.0, s.n, s.k), brdfkit::conductor_f0(s.n, s.k), 1e-15) << metal;
  }
}

TEST(FresnelConductor, RealIndexEqualsDielectric) {
  for (double eta : {1.5, 1 / 1.5, 2.4, 1.01})
    for (int i = 0; i <= 1000; ++i) {
      const double c = i / 1000.0;
      EXPECT_NEAR(fresnel_conductor(c, eta, 0.0), brdfkit::fresnel_dielectric(c, eta), 1e-14)
          << eta << " " << c;
    }
}

TEST(FresnelConductor, AluminiumDipsBelowNormalIncidenceBeforeGrazing) {
  // Conductors need not be monotonic in angle: Al's reflectance falls below F0 near 80 deg.
  const auto table = brdfkit::read_nk_table(nk_path("Al_Rakic"));
  const brdfkit::NkSample s = brdfkit::nk_at(table, 550);
  const double f0 = fresnel_conductor(1.0, s.n, s.k);
  double lowest = 1;
  for (int i = 0; i < 900; ++i)
    lowest = std::min(lowest, fresnel_conductor(std::cos(i / 10.0 * M_PI / 180), s.n, s.k));
  EXPECT_LT(lowest, f0 - 0.01);
  EXPECT_DOUBLE_EQ(fresnel_conductor(0.0, s.n, s.k), 1.0);
}

TEST(FresnelConductor, FloatAgreesWithDouble) {
  const auto table = brdfkit::read_nk_table(nk_path("Au_Johnson"));
  for (double lambda : {450.0, 550.0, 650.0}) {
    const brdfkit::NkSample s = brdfkit::nk_at(table, lambda);
    for (int i = 0; i <= 1000; ++i) {
      const double c = i / 1000.0;
      const float f = fresnel_conductor(static_cast<float>(c), static_cast<float>(s.n),
                                        static_cast<float>(s.k));
      EXPECT_NEAR(f, fresnel_conductor(c, s.n, s.k), 2e-6) << lambda << " " << c;
    }
  }
}

// float keeps its range from |eta + i k| ~ 1e-9 to 1e6 (the division-free terms, ~big^4 in the
// denominator, are rescaled where they would leave it), against double at the same float
// inputs. Mutant: ConductorRange::proven (no rescaling) gives NaN from eta ~ 1e5 and 0 instead
// of 1 at normal incidence for eta ~ 1e-8.
TEST(FresnelConductor, FloatKeepsItsRangeFromTinyToHugeIndices) {
  for (float eta : {1e-9f, 1e-8f, 3e-5f, 0.2f, 1.0f, 4.0f, 7e3f, 1e5f, 1e6f})
    for (float k : {0.0f, 1e-8f, 1e-3f, 3.0f, 1e3f, 1e5f, 1e6f})
      for (int i = 0; i <= 100; ++i) {
        const float c = i / 100.0f;
        const float f = fresnel_conductor(c, eta, k);
        // 2.5e-6: t0 = eta^2 - k^2 - sin^2 cancels for eta ~ 1 near grazing in float (2.0e-6
        // at eta 1, k 1e-3, cos 0.03, as before the division-free form); elsewhere < 1e-6
        EXPECT_NEAR(f, fresnel_conductor(double(c), double(eta), double(k)), 2.5e-6)
            << eta << " " << k << " " << c;
      }
}

TEST(NkTable, RejectsMalformedFiles) {
  EXPECT_THROW(brdfkit::read_nk_table("/nonexistent.yml"), brdfkit::core::InputError);
}

}  // namespace
