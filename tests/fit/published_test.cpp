#include "brdfkit/fit/published.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "brdfkit/core/error.hpp"
#include "brdfkit/fit/sha256.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;

std::string fits() {
  return std::string(BRDFKIT_DATA_DIR) + "/published_fits/ngan_cooktorrance.fit";
}

TEST(NganImport, BothConventionsGiveTheSameBrdf) {
  const auto names = fit::ngan_names(fits());
  EXPECT_EQ(names.size(), 86u);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& name : names) {
    const Material a = fit::import_ngan_cook_torrance(fits(), name, true);
    const Material b = fit::import_ngan_cook_torrance(fits(), name, false);
    EXPECT_EQ(a.params.denominator, Denominator::pi);
    EXPECT_EQ(b.params.denominator, Denominator::four);
    for (int i = 0; i < 200; ++i) {
      auto dir = [&] {
        const double z = u(rng), r = std::sqrt(1 - z * z), p = 6.2831853 * u(rng);
        return Vec3<double>(r * std::cos(p), r * std::sin(p), z);
      };
      const Vec3<double> wi = dir(), wo = dir();
      const Rgb<double> fa = eval_material(a.params, wi, wo), fb = eval_material(b.params, wi, wo);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(fa[c], fb[c], 1e-12 * std::max(1.0, fa[c])) << name;
    }
  }
}

TEST(NganImport, GoldMetallicPaintAsPublished) {
  // fitting.md §3.1: rho_d .0657 .0312 .00247 | ks .231 .135 .0387 | F0 .663 | m .241
  const Material m = fit::import_ngan_cook_torrance(fits(), "gold-metallic-paint", true);
  EXPECT_DOUBLE_EQ(m.params.kd.x, 0.0657);
  EXPECT_DOUBLE_EQ(m.params.ks.z, 0.0387);
  EXPECT_DOUBLE_EQ(m.params.f0.x, 0.663);
  EXPECT_DOUBLE_EQ(m.params.alpha_x, 0.241);
  EXPECT_EQ(m.params.masking, Masking::v_cavity);
  EXPECT_EQ(m.params.fresnel, FresnelType::schlick);
  EXPECT_THROW(fit::import_ngan_cook_torrance(fits(), "unobtainium", false), core::InputError);
}

// Loew 2012's Cook-Torrance as they wrote it (fitting.md 3.2): rho_d / pi + ks D' G F / (pi cos_i
// cos_o), D' = exp(-tan^2 theta_h / m^2) / (m^2 cos^4 theta_h) (Beckmann without its 1/pi),
// G = min(1, 2 n.h n.o / o.h, 2 n.h n.i / o.h), Cook's exact dielectric F with
// g = sqrt(eta^2 + c^2 - 1), c = i.h; written out here, independently of brdfkit's terms.
TEST(LowImport, MatchesTheirFormulaOnEveryMaterial) {
  const std::string file =
      std::string(BRDFKIT_DATA_DIR) + "/published_fits/low_cooktorrance_E2.fit";
  const auto names = fit::low_names(file);
  EXPECT_EQ(names.size(), 100u);
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (const auto& name : names) {
    const Material m = fit::import_low_cook_torrance(file, name);
    const double a = m.params.alpha_x, eta = m.params.eta.x;
    for (int k = 0; k < 100; ++k) {
      auto dir = [&] {
        const double z = 0.05 + 0.95 * u(rng), r = std::sqrt(1 - z * z), p = 6.2831853 * u(rng);
        return Vec3<double>(r * std::cos(p), r * std::sin(p), z);
      };
      const Vec3<double> wi = dir(), wo = dir();
      Vec3<double> h = wi + wo;
      h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
      const double nh = h.z, c = wi.x * h.x + wi.y * h.y + wi.z * h.z;
      const double t2 = (1 - nh * nh) / (nh * nh);
      const double d = std::exp(-t2 / (a * a)) / (a * a * nh * nh * nh * nh);
      const double g = std::min({1.0, 2 * nh * wo.z / c, 2 * nh * wi.z / c});
      const double gg = std::sqrt(eta * eta + c * c - 1);
      const double f = 0.5 * (gg - c) * (gg - c) / ((gg + c) * (gg + c)) *
                       (1 + std::pow((c * (gg + c) - 1) / (c * (gg - c) + 1), 2));
      const Rgb<double> got = eval_material(m.params, wi, wo);
      for (int ch = 0; ch < 3; ++ch) {
        // the file's ks, recovered from brdfkit's (x 4)
        const double ks = m.params.ks[ch] / 4;
        const double want = m.params.kd[ch] / M_PI + ks * d * g * f / (M_PI * wi.z * wo.z);
        const double rel = std::abs(got[ch] - want) / want;
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 1e-10) << name << " channel " << ch;
      }
    }
  }
  std::printf("largest relative difference over 100 materials x 100 pairs: %.2e\n", worst);
  const Material ab = fit::import_low_cook_torrance(file, "alum-bronze");
  EXPECT_DOUBLE_EQ(ab.params.kd.x, 0.0804);
  EXPECT_DOUBLE_EQ(ab.params.ks.x, 4 * 0.06907);
  EXPECT_DOUBLE_EQ(ab.params.alpha_x, 0.067645);
  EXPECT_DOUBLE_EQ(ab.params.eta.x, 2.15363);
  EXPECT_THROW(fit::import_low_cook_torrance(file, "unobtainium"), core::InputError);
  // a Ngan file is not a Loew file: the error names the line
  EXPECT_THROW(fit::import_low_cook_torrance(fits(), "alum-bronze"), core::InputError);
}

TEST(Sha256, MatchesTheFipsVectorsAndSha256sum) {
  EXPECT_EQ(fit::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(fit::sha256_hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(fit::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // computed with sha256sum
  EXPECT_EQ(fit::sha256_file(std::string(BRDFKIT_DATA_DIR) + "/measured/cayman.astm"),
            "996f2b04eeacb26e1813e592909e68bd12acfebd205f06e025c0ff5c7d49119c");
}

}  // namespace
