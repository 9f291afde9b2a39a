#include "brdfkit/brdf/material.hpp"

#include <gtest/gtest.h>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/named_metals.hpp"
#include "brdfkit/core/error.hpp"

namespace {

using namespace brdfkit;

const char* kGood = R"({
  "name": "test", "model": "cook_torrance", "distribution": "beckmann",
  "alpha_x": 0.3, "alpha_y": 0.1, "masking": "smith_separable", "smith_form": "rational",
  "fresnel": {"type": "conductor", "eta": [0.2, 0.4, 1.3], "k": [3.1, 2.4, 1.8]},
  "kd": 0.1, "ks": [1, 0.9, 0.8], "denominator": "pi"})";

TEST(MaterialJson, ParsesEveryKey) {
  const Material m = parse_material(kGood, "good.json");
  const MaterialParams<double>& p = m.params;
  EXPECT_EQ(m.name, "test");
  EXPECT_EQ(p.model, Model::cook_torrance);
  EXPECT_EQ(p.masking, Masking::smith_separable);
  EXPECT_EQ(p.smith_form, SmithForm::rational);
  EXPECT_EQ(p.fresnel, FresnelType::conductor);
  EXPECT_EQ(p.denominator, Denominator::pi);
  EXPECT_DOUBLE_EQ(p.alpha_x, 0.3);
  EXPECT_DOUBLE_EQ(p.alpha_y, 0.1);
  EXPECT_DOUBLE_EQ(p.kd.y, 0.1);
  EXPECT_DOUBLE_EQ(p.k.z, 1.8);
}

TEST(MaterialJson, RoundTripsThroughCanonicalJson) {
  const Material a = parse_material(kGood, "good.json");
  const Material b = material_from_json(material_to_json(a), "round.json");
  EXPECT_EQ(material_to_json(a), material_to_json(b));
  EXPECT_EQ(b.params.alpha_y, a.params.alpha_y);
}

TEST(MaterialJson, SchlickF0FromEtaFollowsTheNotes) {
  const Material m = parse_material(
      R"({"model":"cook_torrance","distribution":"gaussian","alpha":0.2,"masking":"v_cavity",
          "fresnel":{"type":"schlick","eta":1.5,"cosine":"n_dot_wo"}})",
      "s.json");
  EXPECT_NEAR(m.params.f0.x, 0.04, 1e-15);
  EXPECT_EQ(m.params.schlick_cosine, SchlickCosine::n_dot_wo);
  EXPECT_GT(m.params.gaussian_k, 0);
}

// Every error names the key (or byte) and says what was found.
void expect_error(const std::string& json, const std::string& needle) {
  try {
    parse_material(json, "bad.json");
    ADD_FAILURE() << "no error for " << json;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

TEST(MaterialJson, RejectsBadInputNamingTheKey) {
  const std::string base =
      R"("model":"cook_torrance","distribution":"beckmann","masking":"v_cavity","fresnel":{"type":"none"})";
  expect_error("{" + base + R"(,"alpha":0.1,"colour":1})", "key \"colour\": unknown key");
  expect_error("{" + base + "}", "key \"alpha\": missing");
  expect_error("{" + base + R"(,"alpha":"0.1"})", "key \"alpha\": expected a number");
  expect_error("{" + base + R"(,"alpha":0})",
               "key \"alpha\": expected a number in [1e-4, 100], found 0");
  expect_error("{" + base + R"(,"alpha":-0.5})", "found -0.5");
  expect_error("{" + base + R"(,"alpha":1e-5})", "key \"alpha\"");
  expect_error("{" + base + R"(,"alpha":0.1,"kd":[0.1,-0.2,0.3]})", "key \"kd[1]\"");
  expect_error("{" + base + R"(,"alpha":0.1,"kd":[0.1,0.2]})",
               "key \"kd\": expected a number or an array");
  expect_error(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"dielectric","eta":0}})",
      "key \"fresnel.eta\"");
  expect_error(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"dielectric"}})",
      "key \"fresnel.eta\": missing");
  expect_error(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.1,"masking":"smith","fresnel":{"type":"none"}})",
      "key \"masking\": expected one of");
  expect_error(R"({"model":"phong"})", "key \"model\"");
  expect_error(R"({"model":"lambert","kd":0.5,)", "byte");
  expect_error(R"([1,2])", "expected a JSON object");
  expect_error("{" + base + R"(,"alpha":0.1,"denominator":"3"})", "key \"denominator\"");
  expect_error(
      R"({"model":"cook_torrance","distribution":"gaussian","alpha_x":0.1,"alpha_y":0.2,"masking":"v_cavity","fresnel":{"type":"none"}})",
      "isotropic");
}

// A metal by name (named_metals.hpp): its parameters per channel, written back as numbers, so
// the canonical JSON reads the same everywhere; the element alone where one table has it.
std::string named(const std::string& type, const std::string& metal) {
  return R"({"model":"cook_torrance","distribution":"ggx","alpha":0.2,"masking":"smith_correlated","fresnel":{"type":")" +
         type + R"(","material":)" + metal + "}}";
}

TEST(MaterialJson, AMetalByNameTakesItsParametersFromTheTable) {
  std::string why;
  const NamedMetal* cu = find_named_metal("Cu_Johnson", why);
  ASSERT_NE(cu, nullptr) << why;
  EXPECT_EQ(find_named_metal("Cu", why), cu);
  const Material c = parse_material(named("conductor", "\"Cu\""), "cu.json");
  const Material f = parse_material(named("f82_tint", "\"Cu_Johnson\""), "cu.json");
  const Material sch = parse_material(named("schlick", "\"Cu\""), "cu.json");  // F82's f0
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(c.params.eta[ch], cu->eta[ch]);
    EXPECT_EQ(c.params.k[ch], cu->k[ch]);
    EXPECT_EQ(f.params.f0[ch], cu->f0[ch]);
    EXPECT_EQ(f.params.f82_tint[ch], cu->tint[ch]);
    EXPECT_EQ(sch.params.f0[ch], cu->f0[ch]);
  }
  const nlohmann::json j = material_to_json(c);
  EXPECT_TRUE(j.at("fresnel").at("eta").is_array()) << j.dump();
  EXPECT_FALSE(j.at("fresnel").contains("material")) << j.dump();
  EXPECT_EQ(material_to_json(material_from_json(j, "round.json")), j);
}

TEST(MaterialJson, AMetalByNameIsRefusedNamingTheKey) {
  expect_error(named("conductor", "\"Xx\""), R"(key "fresnel.material": unknown metal "Xx")");
  expect_error(named("conductor", "\"Al\""),
               R"(key "fresnel.material": "Al" has 2 tables: name one, "Al_McPeak", "Al_Rakic")");
  expect_error(named("conductor", "7"), "expected a metal's name (a string), found");
  expect_error(
      named("dielectric", "\"Cu\""),
      R"(a metal by name is a "conductor", "schlick" or "f82_tint" Fresnel, not "dielectric")");
  expect_error(R"({"model":"cook_torrance","distribution":"ggx","alpha":0.2,"masking":"v_cavity",
                   "fresnel":{"type":"conductor","material":"Cu","k":3}})",
               R"(key "fresnel.k": give either "material" or the metal's parameters, not both)");
  // gold's red reflectance is above 1 in linear sRGB: no F82 curve in [0, 1] has it
  expect_error(named("f82_tint", "\"Au\""),
               R"(key "fresnel.material": Au_Johnson's f0_r 1.03761493 is not in [0, 1])");
  EXPECT_NO_THROW(parse_material(named("conductor", "\"Au\""), "au.json"));
  expect_error(R"({"model":"cook_torrance","distribution":"ggx","alpha":0.2,"masking":"v_cavity",
                   "fresnel":{"type":"schlick","material":"Cu","eta":1.5}})",
               R"(key "fresnel.eta": give either "material" or the metal's parameters, not both)");
}

TEST(MaterialParams, ValidationRejectsBadParametersWithoutClamping) {
  MaterialParams<double> p;
  p.alpha_x = p.alpha_y = 0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.alpha_x = p.alpha_y = std::nan("");
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.alpha_x = p.alpha_y = 0.2;
  p.eta = {1.5, -1, 1.5};
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.eta = Rgb<double>(1.5);
  p.kd = {0, std::numeric_limits<double>::infinity(), 0};
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.kd = Rgb<double>(0);
  EXPECT_NO_THROW(validate(p));
  Material m;
  m.params = p;
  m.params.alpha_x = -1;
  EXPECT_THROW(AnalyticBrdf{m}, std::invalid_argument);
}

}  // namespace
