// Image-based BRDF measurement end to end: export -> raster -> measure -> fit -> compare.
// A sphere of known material is rendered (the generated GLSL, on llvmpipe) under a directional
// light at six angles from the camera; the G-buffer gives (wi, wo) per pixel; the samples are fit
// with the fitting module; the parameters must come back.
#include <gtest/gtest.h>

#include <cstdio>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/gl/context.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "gl_required.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;

measured::Table photograph(const Material& m) {
  Scene s;
  s.name = "sphere_measure";
  s.camera.position = {0, 0, 6};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 24;
  s.camera.width = s.camera.height = 160;
  s.materials.emplace("m", m);
  Object ball;
  ball.material = "m";
  s.objects = {ball};
  Light l;
  l.type = Light::Type::directional;
  l.intensity = Rgb<double>(3);
  l.shadows = false;
  s.lights = {l};
  return sphere_samples(s, 6);  // light-camera angle 10 .. 150 degrees, as the CLI's --sweep 6
}

class ClosedLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
    BRDFKIT_REQUIRE_CONTEXT(ctx_, why);
  }
  std::unique_ptr<gl::GlContext> ctx_;
};

// Stated tolerance of the recovery: 2% relative on alpha, kd, ks and eta.
constexpr double kTol = 0.02;

// photograph -> fit, from a template of the truth's structure with the parameters `moved` sets
template <class Move>
fit::FitResult fit_from_images(const Material& truth, Move&& moved, std::size_t* count = nullptr) {
  const measured::Table samples = photograph(truth);
  if (count) *count = samples.samples.size();
  Material templ = truth;
  moved(templ.params);
  return fit::fit(samples, templ, fit::FitOptions{});
}

TEST_F(ClosedLoop, RedPlasticSphereParametersAreRecovered) {
  const Material truth =
      load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "red_plastic.json");
  std::size_t count = 0;
  const fit::FitResult r = fit_from_images(
      truth,
      [](MaterialParams<double>& t) {
        t.alpha_x = t.alpha_y = 0.5;
        t.kd = Rgb<double>(0.3);
        t.ks = Rgb<double>(0.3);
        t.eta = Rgb<double>(1.3);
      },
      &count);
  ASSERT_GT(count, 20000u);
  const auto& p = r.material.params;
  std::printf(
      "recovered alpha %.5f (true %.3f), kd %.4f %.4f %.4f, ks %.4f, eta %.4f; rel RMSE %.2e, %zu "
      "samples\n",
      p.alpha_x, truth.params.alpha_x, p.kd.x, p.kd.y, p.kd.z, p.ks.x, p.eta.x, r.metrics.rel_rmse,
      count);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(p.kd[c], truth.params.kd[c], kTol * truth.params.kd[c] + 1e-3) << c;
    EXPECT_NEAR(p.ks[c], truth.params.ks[c], kTol * truth.params.ks[c]) << c;
  }
  EXPECT_NEAR(p.eta.x, truth.params.eta.x, kTol * truth.params.eta.x);
  EXPECT_EQ(r.quality, "good");
}

// A conductor the fitted model can represent (one eta, k for all channels, coloured ks): every
// parameter comes back, eta and k included.
TEST_F(ClosedLoop, GreyConductorParametersAreRecovered) {
  const Material truth =
      parse_material(R"({"name":"grey_metal","model":"cook_torrance","distribution":"beckmann",
    "alpha":0.25,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":1.2,"k":3.0},"kd":0,"ks":[0.9,0.8,0.6]})",
                     "grey_metal.json");
  const fit::FitResult r = fit_from_images(truth, [](MaterialParams<double>& t) {
    t.alpha_x = t.alpha_y = 0.1;
    t.ks = Rgb<double>(0.5);
    t.eta = Rgb<double>(0.5);
    t.k = Rgb<double>(2.0);
  });
  const auto& p = r.material.params;
  std::printf("grey metal: alpha %.5f, ks %.4f %.4f %.4f, eta %.4f, k %.4f; rel RMSE %.2e\n",
              p.alpha_x, p.ks.x, p.ks.y, p.ks.z, p.eta.x, p.k.x, r.metrics.rel_rmse);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(p.ks[c], truth.params.ks[c], kTol * truth.params.ks[c]) << c;
  EXPECT_NEAR(p.eta.x, truth.params.eta.x, kTol * truth.params.eta.x);
  EXPECT_NEAR(p.k.x, truth.params.k.x, kTol * truth.params.k.x);
  EXPECT_EQ(r.quality, "good");
}

// Gold has a different n, k per channel, which the fitted model (Fresnel parameters shared by
// the channels) cannot represent: ks absorbs the colour, eta and k are not gold's, but alpha
// comes back and the fit explains the image to 2%.
TEST_F(ClosedLoop, GoldOutsideTheSharedFresnelModelStillRecoversAlpha) {
  const Material truth = load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" /
                                       "gold_beckmann_smith.json");
  const fit::FitResult r =
      fit_from_images(truth, [](MaterialParams<double>& t) { t.alpha_x = t.alpha_y = 0.1; });
  const auto& p = r.material.params;
  std::printf("gold: alpha %.5f (true %.4f), ks %.4f, rel RMSE %.2e\n", p.alpha_x,
              truth.params.alpha_x, p.ks.x, r.metrics.rel_rmse);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  EXPECT_LT(r.metrics.rel_rmse, 0.02);
}

}  // namespace
