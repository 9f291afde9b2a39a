// The fit's parameter vector (layout.hpp): its bounds are the table's search boxes, its Fresnel
// slots hold the template's Fresnel parameters, and pack/unpack are inverse.
#include "brdfkit/fit/layout.hpp"

#include "brdfkit/brdf/material.hpp"
#include "mutants.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

TEST(FitLayout, BoundsAreTheTablesSearchBoxes) {
  for (FresnelType f :
       {FresnelType::none, FresnelType::dielectric, FresnelType::conductor, FresnelType::schlick}) {
    MaterialParams<double> s;
    s.fresnel = f;
    double lo[kParams], hi[kParams];
    parameter_bounds(s, lo, hi);
    EXPECT_EQ(std::string(kKdParam.fit_slot) + "_g", parameter_names()[kKd + 1]);
    EXPECT_EQ(std::string(kKsParam.fit_slot) + "_b", parameter_names()[kKs + 2]);
    EXPECT_EQ(std::string(kAlphaParam.fit_slot) + "_x", parameter_names()[kLogAlphaX]);
    EXPECT_EQ(lo[kKd + 1], kKdParam.search.lo);
    EXPECT_EQ(hi[kKs + 2], kKsParam.search.hi);
    EXPECT_EQ(lo[kLogAlphaX], std::log(kAlphaParam.search.lo));
    EXPECT_EQ(hi[kLogAlphaY], std::log(kAlphaParam.search.hi));
    const std::vector<bool> free = free_parameters(s);
    for (int i = 0; i < 2; ++i) {
      const ParamSpec* spec = term(f).params[static_cast<std::size_t>(i)];
      for (int c = 0; c < 3; ++c) {
        const int slot = fresnel_slot(i, c);
        // a single number in the template: one shared value, in the channel-0 slot
        EXPECT_EQ(free[static_cast<std::size_t>(slot)], spec != nullptr && c == 0) << to_string(f);
        EXPECT_EQ(lo[slot], spec ? spec->search.lo : 0) << to_string(f);
        EXPECT_EQ(hi[slot], spec ? spec->search.hi : 0) << to_string(f);
      }
      if (spec) {
        EXPECT_EQ(slot_label(s, fresnel_slot(i, 0)), std::string(spec->json));
        // the slot the table names for it is the one the layout gives it
        EXPECT_EQ(std::string(spec->fit_slot),
                  parameter_names()[static_cast<std::size_t>(fresnel_slot(i, 0))]);
      }
    }
    // given as [r, g, b]: fitted per channel, in three slots, labelled per channel
    s.fresnel_rgb = 3;
    const std::vector<bool> rgb = free_parameters(s);
    for (int i = 0; i < 2; ++i) {
      const ParamSpec* spec = term(f).params[static_cast<std::size_t>(i)];
      if (!spec) continue;
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(rgb[static_cast<std::size_t>(fresnel_slot(i, c))]) << to_string(f);
        EXPECT_EQ(slot_label(s, fresnel_slot(i, c)), std::string(spec->json) + "_" + "rgb"[c]);
      }
    }
  }
}

TEST(FitLayout, UnpackInvertsPackForEveryFresnelEntry) {
  for (FresnelType f :
       {FresnelType::none, FresnelType::dielectric, FresnelType::conductor, FresnelType::schlick}) {
    MaterialParams<double> p;
    p.fresnel = f;
    p.kd = {0.1, 0.2, 0.3};
    p.ks = {0.4, 0.5, 0.6};
    p.alpha_x = 0.07, p.alpha_y = 0.3;
    p.eta = Rgb<double>(1.7), p.k = Rgb<double>(2.5), p.f0 = Rgb<double>(0.3);
    const std::vector<double> x = pack(p);
    const MaterialParams<double> q = unpack(p, x);
    EXPECT_EQ(pack(q), x) << to_string(f);
    EXPECT_DOUBLE_EQ(q.alpha_y, 0.3);
    EXPECT_DOUBLE_EQ(q.ks.z, 0.6);
    for (int i = 0; i < 2; ++i)
      if (const ParamSpec* spec = fresnel_slot_param(f, i)) {
        EXPECT_EQ(q.colour(spec->json)->x, p.colour(spec->json)->x) << spec->json;
      }
    // per channel: every channel comes back; shared: channel 0 for all three
    MaterialParams<double> r = p;
    r.eta = {1.2, 1.4, 1.9}, r.k = {3.1, 2.4, 1.8}, r.f0 = {0.9, 0.6, 0.3};
    r.fresnel_rgb = 1;  // the first parameter per channel, the second shared
    const MaterialParams<double> back = unpack(r, pack(r));
    for (int i = 0; i < 2; ++i) {
      const ParamSpec* spec = fresnel_slot_param(f, i);
      if (!spec) continue;
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ((*back.colour(spec->json))[c], (*r.colour(spec->json))[i == 0 ? c : 0])
            << spec->json << " channel " << c;
      }
    }
  }
}

// The JSON form decides: a Fresnel parameter written as [r, g, b] is per channel, a number is
// shared; the writer keeps the form, so a fitted material read back fits the same way.
TEST(FitLayout, TheTemplatesJsonFormDecidesPerChannel) {
  const Material a = parse_material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"conductor","eta":[0.2,0.4,1.3],"k":3}})",
      "a.json");
  EXPECT_EQ(a.params.fresnel_rgb, 1u);
  EXPECT_TRUE(fresnel_per_channel(a.params, 0));
  EXPECT_FALSE(fresnel_per_channel(a.params, 1));
  const nlohmann::json j = material_to_json(a);
  EXPECT_TRUE(j["fresnel"]["eta"].is_array());
  EXPECT_TRUE(j["fresnel"]["k"].is_number());
  EXPECT_EQ(material_from_json(j, "b.json").params.fresnel_rgb, 1u);
  // [v, v, v] is per channel too: the form, not the values, decides
  const Material g = parse_material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"schlick","f0":[0.5,0.5,0.5]}})",
      "g.json");
  EXPECT_EQ(g.params.fresnel_rgb, 1u);
  EXPECT_TRUE(material_to_json(g)["fresnel"]["f0"].is_array());
  const Material e = parse_material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"schlick","eta":[1.5,1.6,1.7]}})",
      "e.json");
  EXPECT_EQ(e.params.fresnel_rgb, 1u);
}

// Two lobes: lobe 2's slots follow lobe 1's, named "lobe2." + the name; its kd is fixed (one
// diffuse term); pack and unpack are inverse over both.
TEST(FitLayout, ASecondLobeHasItsOwnSlotsButNoDiffuse) {
  const Material m = test_support::material(R"({"model": "cook_torrance", "kd": 0.1, "lobes": [
      {"ks": 0.8, "distribution": "ggx", "alpha": 0.1, "masking": "smith_correlated",
       "fresnel": {"type": "dielectric", "eta": 1.5}},
      {"ks": [0.4, 0.3, 0.2], "distribution": "beckmann", "alpha": 0.4, "masking": "v_cavity",
       "fresnel": {"type": "conductor", "eta": [0.2, 0.4, 1.3], "k": 3}}]})");
  const Structure s = lobes_of(m);
  ASSERT_EQ(slot_count(s), 2 * kParams);
  EXPECT_EQ(parameter_name(kParams + kKs + 1), "lobe2.ks_g");
  EXPECT_EQ(parameter_name(kLogAlphaX), "log_alpha_x");
  EXPECT_EQ(slot_label(s, kParams + fresnel_slot(0, 2)), "lobe2.eta_b");
  EXPECT_EQ(slot_label(s, kParams + fresnel_slot(1, 0)), "lobe2.k");
  const std::vector<bool> free = free_parameters(s);
  int n = 0;
  for (int k = 0; k < slot_count(s); ++k) n += free[static_cast<std::size_t>(k)];
  // kd 3; lobe 1: ks 3, alpha, eta; lobe 2: ks 3, alpha, eta x 3, k
  EXPECT_EQ(n, 3 + 5 + 8);
  for (int c = 0; c < 3; ++c) EXPECT_FALSE(free[static_cast<std::size_t>(kParams + kKd + c)]);
  const std::vector<double> x = pack(s);
  const Material back = unpack_material(m, x);
  const std::vector<double> y = pack(lobes_of(back));
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(y[k], x[k], 1e-15 * std::abs(x[k]));
  EXPECT_NEAR(back.lobes[0].alpha_x, 0.4, 1e-15);  // through exp(log alpha)
  EXPECT_EQ(back.lobes[0].eta, m.lobes[0].eta);
  EXPECT_EQ(back.lobes[0].kd, Rgb<double>(0));
}

}  // namespace
