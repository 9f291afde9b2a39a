#include "brdfkit/fit/published.hpp"

#include <gtest/gtest.h>

#include <random>

#include "brdfkit/core/error.hpp"
#include "brdfkit/fit/sha256.hpp"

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
