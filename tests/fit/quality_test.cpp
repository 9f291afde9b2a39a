// The quality grade weighs the whole lobe (Metrics::log_ratio_rms): a fit whose specular peak
// is right and whose diffuse is wrong everywhere else is not "good", although the relative RMSE
// of f cos, which the peak samples carry, says it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

// A glossy coat on a dark base: almost all of f cos is in the peak.
const char* kGloss =
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.05,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.01,"ks":1})";

TEST(FitQuality, TheTruthIsGoodAndATenfoldDiffuseIsPoor) {
  measured::GonioOptions go = measured::parse_grid("astm-like");
  go.noise = 0.01;
  const MaterialParams<double> truth = test_support::material(kGloss).params;
  const measured::Table sel = select_samples(
      measured::measure(AnalyticBrdf(test_support::material(kGloss)), go, "gloss"), 80);
  const Metrics right = evaluate(sel, truth);
  // 1% log-normal noise: the RMS log ratio of the truth is the noise, ~0.01
  EXPECT_LT(right.log_ratio_rms, 0.02);
  EXPECT_LT(right.log_ratio_rms, FitResult::kGoodBelow);
  MaterialParams<double> wrong = truth;
  wrong.kd = truth.kd * 10.0;
  const Metrics bad = evaluate(sel, wrong);
  // the old grade's metric still calls it good: the peak carries it
  ASSERT_LT(bad.rel_rmse, 0.15) << "the case does not show what it should";
  // off the peak, where most of the solid angle is, the ratio is ~10 (log 2.3)
  EXPECT_GT(bad.log_ratio_rms, FitResult::kFairBelow);
}

// cayman (Cornell, a metallic lacquer): the fit's peak is right, relative RMSE 0.02, and it was
// graded "good". Off the specular direction its diffuse is far above the data; at theta_i =
// 80 deg the median of fit / data over the samples more than 20 deg from the half-vector
// peak is > 10. Such a fit must not be graded good.
TEST(FitQuality, CaymanIsNotCarriedByItsPeak) {
  const measured::Table t =
      measured::read_table(std::string(BRDFKIT_DATA_DIR) + "/measured/cayman.astm");
  const FitResult r = fit::fit(t, default_template("cook-torrance"), FitOptions{});
  ASSERT_LT(r.metrics.rel_rmse, 0.15) << "the old grade would not have said good";
  const Rgb<double> lum(0.2126, 0.7152, 0.0722);
  std::vector<double> ratio;
  for (std::size_t j = 0; j < t.samples.size(); ++j) {
    const auto& s = t.samples[j];
    if (!s.valid || std::abs(std::acos(s.wi.z) * 180 / M_PI - 80) > 1) continue;
    const Vec3<double> h = s.wi + s.wo;
    if (std::acos(h.z / std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z)) < 20 * M_PI / 180) continue;
    const Rgb<double> f = eval_material(r.material.params, s.wi, s.wo), y = t.f(j);
    const double data = y.x * lum.x + y.y * lum.y + y.z * lum.z;
    if (data > 0) ratio.push_back((f.x * lum.x + f.y * lum.y + f.z * lum.z) / data);
  }
  ASSERT_GT(ratio.size(), 50u);
  std::nth_element(ratio.begin(), ratio.begin() + static_cast<long>(ratio.size() / 2), ratio.end());
  EXPECT_GT(ratio[ratio.size() / 2], 10) << "the fit's diffuse at theta_i 80 deg is not far off";
  EXPECT_NE(r.quality, "good") << "RMS log ratio " << r.metrics.log_ratio_rms;
  EXPECT_GE(r.metrics.log_ratio_rms, FitResult::kGoodBelow);
}

}  // namespace
