// A fit that ends at a limit of its search says so (FitResult::at_bound): there the data may want
// a value the model's range does not have, and the sigma is no Gaussian 1-sigma. Each case
// below is built so that the limit is where the fit must end, beside a case that must not be
// flagged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "brdfkit/fit/block.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

FitResult fit_measured(const Brdf& truth, const std::string& template_json) {
  measured::GonioOptions go = measured::parse_grid("astm-like");
  go.noise = 0.01;
  go.seed = 5;
  const measured::Table data = measured::measure(truth, go, "truth");
  return fit::fit(data, test_support::material(template_json), FitOptions{});
}

FitResult fit_measured(const std::string& truth_json, const std::string& template_json) {
  return fit_measured(AnalyticBrdf(test_support::material(truth_json)), template_json);
}

// A surface whose specular reflection falls toward grazing (f x cos theta_d), which no
// dielectric Fresnel does: they all rise, least for the largest eta.
class DimsAtGrazing : public test_support::Forwarding {
 public:
  using Forwarding::Forwarding;
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    const Vec3<double> s = wi + wo;
    const double cos_d =
        (wi.x * s.x + wi.y * s.y + wi.z * s.z) / std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    return b_.eval(wi, wo) * cos_d;
  }
};

const AtBound* find(const FitResult& r, const std::string& parameter) {
  const auto it = std::find_if(r.at_bound.begin(), r.at_bound.end(),
                               [&](const AtBound& b) { return b.parameter == parameter; });
  return it == r.at_bound.end() ? nullptr : &*it;
}

std::string listed(const FitResult& r) {
  std::string s;
  for (const auto& b : r.at_bound) s += b.to_json().dump() + " ";
  return s.empty() ? "(none)" : s;
}

const char* kDielectric =
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":[0.4,0.2,0.1],"ks":0.5})";

TEST(FitAtBound, NormalFitIsNotFlagged) {
  const FitResult r = fit_measured(kDielectric, kDielectric);
  EXPECT_TRUE(r.at_bound.empty()) << listed(r);
}

// Data that dim toward grazing: the fit runs eta to its upper bound 10, as on acryl_blue.
TEST(FitAtBound, EtaDrivenToItsUpperBoundIsFlagged) {
  const AnalyticBrdf specular(test_support::material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.1,"masking":"smith_correlated","fresnel":{"type":"none"},"kd":0,"ks":0.5})"));
  const FitResult r = fit_measured(DimsAtGrazing(specular), kDielectric);
  const AtBound* b = find(r, "fresnel_0");
  ASSERT_NE(b, nullptr) << "eta " << r.material.params.eta.x << ", flagged: " << listed(r);
  EXPECT_EQ(b->which, "upper");
  EXPECT_EQ(b->limit, 10);
  EXPECT_NEAR(b->value, 10, 1e-2);
}

// A pure conductor has no diffuse term: kd = 0 is the lower bound, and it is where the fit ends.
TEST(FitAtBound, ZeroDiffuseIsAtItsLowerBound) {
  const char* conductor =
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":0.2,"k":3},"kd":0,"ks":[1,0.8,0.4]})";
  const FitResult r = fit_measured(conductor, conductor);
  for (const char* kd : {"kd_r", "kd_g", "kd_b"}) {
    const AtBound* b = find(r, kd);
    ASSERT_NE(b, nullptr) << kd << ": " << listed(r);
    EXPECT_EQ(b->which, "lower");
  }
  EXPECT_EQ(find(r, "log_alpha_x"), nullptr) << listed(r);
}

// alpha 0.006 is below the start grid's second point (0.005 x 200^(1/11) = 0.0081): flagged;
// alpha 0.012, above it, is not.
TEST(FitAtBound, AlphaBesideTheGridFloorIsFlagged) {
  auto with_alpha = [](double a) {
    return R"({"model":"cook_torrance","distribution":"beckmann","alpha":)" + std::to_string(a) +
           R"(,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.2,"ks":0.5})";
  };
  const FitResult low = fit_measured(with_alpha(0.006), kDielectric);
  const AtBound* b = find(low, "log_alpha_x");
  ASSERT_NE(b, nullptr) << "alpha " << low.material.params.alpha_x << ": " << listed(low);
  EXPECT_EQ(b->which, "grid floor");
  EXPECT_EQ(b->limit, kGridAlphaMin);
  EXPECT_NEAR(b->value, low.material.params.alpha_x, 1e-15);
  const FitResult higher = fit_measured(with_alpha(0.012), kDielectric);
  EXPECT_EQ(find(higher, "log_alpha_x"), nullptr)
      << "alpha " << higher.material.params.alpha_x << ": " << listed(higher);
}

// A parameter that reaches its bound in a round of the solve by steps that kept to their model,
// and sits on it when a later round begins, is held there after its first step that falls short:
// it is not left free on the bound while every step is projected onto it. Gold fitted with a
// dielectric Fresnel: the start from the sharpest chosen grid alpha runs eta to 10 in its first
// round, which LinearConvergence ends; left free on the bound from there, it crawled at 2-35% of
// the predicted decrease to the iteration cap (50 of 50), now it converges in about 30.
TEST(FitAtBound, AParameterThatReachedItsBoundIsHeldThere) {
  measured::GonioOptions go = measured::parse_grid("merl");
  go.noise = 0.01;
  go.seed = 1;
  const AnalyticBrdf gold(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/gold_beckmann_smith.json"));
  const FitResult r = fit::fit(measured::measure(gold, go, "gold"),
                               test_support::material(kDielectric), FitOptions{});
  ASSERT_FALSE(r.starts.empty());
  bool at_ten = false;
  for (const StartResult& s : r.starts) {
    EXPECT_LT(s.iterations, FitOptions{}.max_iterations)
        << "the start from alpha " << s.alpha0 << " ran to the iteration cap";
    at_ten = at_ten || s.params[kFresnel0] == 10;
  }
  EXPECT_TRUE(at_ten) << "no start ran eta to its bound: the case no longer tests the hold";
}

// The Cornell measurements: acryl_blue ends at eta = 10, cayman at alpha 0.0059.
TEST(FitAtBound, CornellFitsSayWhereTheyStopped) {
  const std::string dir = std::string(BRDFKIT_DATA_DIR) + "/measured/";
  const FitResult acryl = fit::fit(measured::read_table(dir + "acryl_blue.astm"),
                                   default_template("cook-torrance"), FitOptions{});
  const AtBound* eta = find(acryl, "fresnel_0");
  ASSERT_NE(eta, nullptr) << listed(acryl);
  EXPECT_EQ(eta->which, "upper");
  const FitResult cayman = fit::fit(measured::read_table(dir + "cayman.astm"),
                                    default_template("cook-torrance"), FitOptions{});
  const AtBound* alpha = find(cayman, "log_alpha_x");
  ASSERT_NE(alpha, nullptr) << listed(cayman);
  EXPECT_EQ(alpha->which, "grid floor");
}

}  // namespace

// Basins (block.hpp): starts that end at the same optimum share one; a different optimum, or
// the same cost at different parameters (a degenerate valley), is another.
TEST(FitBasins, StartsAtTheSameOptimumShareOne) {
  const Material m = test_support::material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.1,"ks":0.5})");
  FitResult r;
  const std::vector<double> x = pack(m.params);
  std::vector<double> y = x, z = x;
  y[kLogAlphaX] += 0.5;   // another alpha
  z[kLogAlphaX] += 1e-5;  // the same optimum, to the solver's precision
  r.starts = {{0.2, 1.0, x, 10, {}},
              {0.6, 3.0, y, 10, {}},
              {0.05, 1.0 + 1e-8, z, 10, {}},
              {0.9, 1.0, y, 10, {}}};
  const std::vector<Basin> b = basins(r, {m.params});
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].starts, (std::vector<std::size_t>{0, 2}));
  EXPECT_DOUBLE_EQ(b[0].cost_ratio, 1);
  EXPECT_EQ(b[1].starts, (std::vector<std::size_t>{3}));  // same cost, other parameters
  EXPECT_EQ(b[2].starts, (std::vector<std::size_t>{1}));
  EXPECT_DOUBLE_EQ(b[2].cost_ratio, 3);
}
