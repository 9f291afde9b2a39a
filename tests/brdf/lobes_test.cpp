// Several specular lobes: the material JSON's "lobes", evaluation as the sum of the lobes, and
// sampling as the mixture of their samplers. The references are one-lobe materials written
// out separately, evaluated on their own.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/material.hpp"
#include "brdfkit/core/error.hpp"

namespace {

using namespace brdfkit;

const std::string kLobe1 = R"("ks": 0.9, "distribution": "ggx", "alpha": 0.06,
  "masking": "smith_correlated", "fresnel": {"type": "dielectric", "eta": 1.5})";
const std::string kLobe2 = R"("ks": [0.5, 0.25, 0.2], "distribution": "beckmann",
  "alpha_x": 0.35, "alpha_y": 0.2, "masking": "smith_separable",
  "fresnel": {"type": "schlick", "f0": [0.04, 0.05, 0.06]})";
const std::string kTwo = R"({"name": "two", "model": "cook_torrance", "kd": [0.18, 0.05, 0.03],
  "lobes": [{)" + kLobe1 +
                         "}, {" + kLobe2 + "}]}";

Material one(const std::string& lobe, const std::string& kd) {
  return parse_material(R"({"model": "cook_torrance", "kd": )" + kd + ", " + lobe + "}",
                        "one.json");
}

Vec3<double> random_direction(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double z = u(rng), phi = 2 * M_PI * u(rng), r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

TEST(Lobes, ReadsEachLobeAndWritesThemBack) {
  const Material m = parse_material(kTwo, "two.json");
  ASSERT_EQ(m.lobes.size(), 1u);
  EXPECT_EQ(m.params.distribution, Distribution::ggx);
  EXPECT_DOUBLE_EQ(m.params.kd.x, 0.18);
  EXPECT_EQ(m.lobes[0].distribution, Distribution::beckmann);
  EXPECT_EQ(m.lobes[0].fresnel, FresnelType::schlick);
  EXPECT_EQ(m.lobes[0].fresnel_rgb, 1u);
  EXPECT_DOUBLE_EQ(m.lobes[0].alpha_y, 0.2);
  EXPECT_EQ(m.lobes[0].kd, Rgb<double>(0));  // one diffuse term, in the first lobe's params
  const nlohmann::json j = material_to_json(m);
  ASSERT_TRUE(j.contains("lobes"));
  EXPECT_FALSE(j.contains("alpha"));
  const Material back = material_from_json(j, "back.json");
  EXPECT_EQ(material_to_json(back), j);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3<double> wi = random_direction(rng), wo = random_direction(rng);
    EXPECT_EQ(eval_material(back, wi, wo), eval_material(m, wi, wo));
  }
  // a one-lobe material keeps the one-lobe form
  EXPECT_FALSE(material_to_json(one(kLobe1, "0.5")).contains("lobes"));
  // "lobes" with a single entry is that one-lobe material
  const Material single = parse_material(
      R"({"model": "cook_torrance", "kd": 0.5, "lobes": [{)" + kLobe1 + "}]}", "single.json");
  EXPECT_TRUE(single.lobes.empty());
  nlohmann::json js = material_to_json(single), jo = material_to_json(one(kLobe1, "0.5"));
  js.erase("name");
  jo.erase("name");
  EXPECT_EQ(js, jo);
}

TEST(Lobes, EvaluateToTheSumOfTheLobesEvaluatedAlone) {
  const AnalyticBrdf two(parse_material(kTwo, "two.json"));
  const AnalyticBrdf a(one(kLobe1, "[0.18, 0.05, 0.03]")), b(one(kLobe2, "0"));
  std::mt19937_64 rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Vec3<double> wi = random_direction(rng), wo = random_direction(rng);
    const Rgb<double> want = a.eval(wi, wo) + b.eval(wi, wo), got = two.eval(wi, wo);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(got[c], want[c]);
  }
  EXPECT_FALSE(two.claims_isotropy());   // the second lobe is anisotropic
  EXPECT_EQ(two.microfacet(), nullptr);  // the microfacet checks are one lobe's
  EXPECT_DOUBLE_EQ(two.width(), 0.06);
}

// pdf = p_d cos / pi + sum_l p_l pdf_l, p proportional to max(kd) and each max(ks); pdf_l is
// a kd = 0 one-lobe material's pdf (all its probability on the lobe).
TEST(Lobes, PdfIsTheMixtureOfTheLobesPdfs) {
  const AnalyticBrdf two(parse_material(kTwo, "two.json"));
  const AnalyticBrdf a(one(kLobe1, "0")), b(one(kLobe2, "0"));
  const double wd = 0.18, wa = 0.9, wb = 0.5, total = wd + wa + wb;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Vec3<double> wi = random_direction(rng), wo = random_direction(rng);
    const double want = (wd * wi.z / M_PI + wa * a.pdf(wo, wi) + wb * b.pdf(wo, wi)) / total;
    EXPECT_NEAR(two.pdf(wo, wi), want, 1e-14 * want);
  }
  // every sample's pdf is pdf() at its direction, and its weight f cos / pdf
  for (int i = 0; i < 500; ++i) {
    const Vec3<double> wo = random_direction(rng);
    const Vec2<double> u(std::uniform_real_distribution<double>(0, 1)(rng),
                         std::uniform_real_distribution<double>(0, 1)(rng));
    const BrdfSample s = two.sample(wo, u);
    if (!s.valid) continue;
    EXPECT_DOUBLE_EQ(s.pdf, two.pdf(wo, s.wi));
  }
}

// Lobes with ks 0 have no probability; rounding can still leave u.x between the sum of the
// lobes' probabilities and the total (kd 0.1, ks 0.1, 0.2, 0: 0.75 against 0.7500000000000001):
// such a u picks the last lobe that has a probability, never the empty one (a 0/0 there).
TEST(Lobes, AZeroKsLobeIsNeverSampled) {
  const std::string lobe = R"("distribution": "ggx", "alpha": 0.3, "masking": "smith_correlated",
    "fresnel": {"type": "none"}, "ks": )";
  const AnalyticBrdf f(parse_material(R"({"model": "cook_torrance", "kd": 0.1, "lobes": [{)" +
                                          lobe + "0.1}, {" + lobe + "0.2}, {" + lobe + "0}]}",
                                      "zero.json"));
  const Vec3<double> wo(0.3, 0.1, 0.948683);
  for (double ux : {0.75, std::nextafter(0.75, 1.0), 0.2, 0.5, 0.0}) {
    const BrdfSample s = f.sample(wo, {ux, 0.37});
    // a direction (below the horizon is an invalid sample, not an error), never NaN
    EXPECT_TRUE(std::isfinite(s.wi.x) && std::isfinite(s.wi.y) && std::isfinite(s.wi.z)) << ux;
    if (!s.valid) continue;
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(s.weight[c])) << ux;
    EXPECT_DOUBLE_EQ(s.pdf, f.pdf(wo, s.wi));
  }
}

TEST(Lobes, BadInputNamesTheLobeAndTheKey) {
  auto error = [](const std::string& text) {
    try {
      parse_material(text, "bad.json");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = R"({"model": "cook_torrance", "kd": 0.1, )";
  EXPECT_NE(error(head + R"("lobes": [{)" + kLobe1 + R"(}, {"ks": 1, "distribution": "ggx",
    "alpha": 0, "masking": "v_cavity", "fresnel": {"type": "none"}}]})")
                .find("bad.json: key \"lobes[1].alpha\": expected a number in [1e-4, 100]"),
            std::string::npos);
  EXPECT_NE(error(head + R"("lobes": [{)" + kLobe1 + R"(}, {"ks": 1, "distribution": "ggx",
    "alpha": 0.1, "masking": "v_cavity", "fresnel": {"type": "conductor", "eta": -1, "k": 1}}]})")
                .find("key \"lobes[1].fresnel.eta\""),
            std::string::npos);
  EXPECT_NE(error(head + R"("lobes": [{)" + kLobe1 + R"(, "kd": 0.2}]})")
                .find("key \"lobes[0].kd\": unknown key"),
            std::string::npos);
  EXPECT_NE(error(head + R"("alpha": 0.1, "lobes": [{)" + kLobe1 + "}]}")
                .find("key \"alpha\": with \"lobes\""),
            std::string::npos);
  EXPECT_NE(error(head + R"("lobes": []})").find("key \"lobes\": expected an array of 1 to 4"),
            std::string::npos);
  std::string five = head + R"("lobes": [)";
  for (int i = 0; i < 5; ++i) five += std::string(i ? ", " : "") + "{" + kLobe1 + "}";
  EXPECT_NE(error(five + "]}").find("array of 5"), std::string::npos);
  EXPECT_NE(
      error(R"({"model": "lambert", "kd": 0.5, "lobes": []})").find("key \"lobes\": unknown key"),
      std::string::npos);
}

TEST(Lobes, AFurtherLobeWithADiffuseTermOrABadAlphaIsRefused) {
  const Material m = parse_material(kTwo, "two.json");
  Material bad = m;
  bad.lobes[0].kd = Rgb<double>(0.1);  // a second diffuse term
  EXPECT_THROW(AnalyticBrdf{bad}, std::invalid_argument);
  bad = m;
  bad.lobes[0].alpha_x = -1;
  EXPECT_THROW(AnalyticBrdf{bad}, std::invalid_argument);
}

}  // namespace
