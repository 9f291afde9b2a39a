// The fit's parameter vector (layout.hpp): its bounds are the table's search boxes, its Fresnel
// slots hold the template's Fresnel parameters, and pack/unpack are inverse.
#include "brdfkit/fit/layout.hpp"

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
      EXPECT_EQ(free[static_cast<std::size_t>(kFresnel0 + i)], spec != nullptr) << to_string(f);
      EXPECT_EQ(lo[kFresnel0 + i], spec ? spec->search.lo : 0) << to_string(f);
      EXPECT_EQ(hi[kFresnel0 + i], spec ? spec->search.hi : 0) << to_string(f);
      if (spec) {
        EXPECT_EQ(slot_label(s, kFresnel0 + i), std::string(spec->json));
        // the slot the table names for it is the one the layout gives it
        EXPECT_EQ(std::string(spec->fit_slot),
                  parameter_names()[static_cast<std::size_t>(kFresnel0 + i)]);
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
  }
}

}  // namespace
