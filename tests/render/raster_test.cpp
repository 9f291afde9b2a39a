// The rasterizer (generated GLSL on llvmpipe) against the CPU reference, the pruned shader
// against the full one, and the image checks' power to reject a broken renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "brdfkit/gl/context.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "brdfkit/tools/spirv.hpp"
#include "gl_required.hpp"
#include "sanitized.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;

// Stated image tolerances (interior pixels: covered in both images, away from silhouettes and
// from the reference's shadow edges). They allow for the tessellation (96 x 48 spheres with
// interpolated normals), fp32 and texture filtering; silhouettes and shadow-map edges differ by
// construction and are reported, bounded in count, not in value.
constexpr double kRelRms = 5e-3;
constexpr double kP99 = 2e-2;
constexpr double kMaxEdgeFraction =
    0.2;  // silhouette + shadow-edge pixels / covered pixels, at 200 x 150
constexpr double kMaxCoverageMismatch = 2e-3;

class Raster : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
    BRDFKIT_REQUIRE_CONTEXT(ctx_, why);
  }
  std::unique_ptr<gl::GlContext> ctx_;
};

Scene small(const std::string& name) {
  Scene s = builtin_scene(name);
  s.camera.width = 200;
  s.camera.height = 150;
  return s;
}

void expect_within_tolerance(const ImageError& e, const std::string& tag) {
  std::printf("%s: %s\n", tag.c_str(), e.summary().c_str());
  EXPECT_LE(e.rel_rms, kRelRms) << tag;
  EXPECT_LE(e.p99, kP99) << tag;
  EXPECT_LE(double(e.silhouette + e.shadow_edge) / double(e.covered), kMaxEdgeFraction) << tag;
  EXPECT_LE(double(e.coverage_mismatch) / double(e.pixels), kMaxCoverageMismatch) << tag;
  EXPECT_GT(e.interior, e.covered / 2) << tag;
}

TEST_F(Raster, BuiltInScenesMatchTheReference) {
  for (const auto& name : builtin_scene_names()) {
    const Scene s = small(name);
    const ShadingTables t = shading_tables(s);
    const RenderBuffers img = render_raster(s, t, generate_scene_shader(s));
    const RenderBuffers ref = render_reference(s, t);
    for (float v : img.color.data) ASSERT_TRUE(std::isfinite(v)) << name;
    expect_within_tolerance(compare_images(img, ref), name);
  }
}

TEST(RasterFallback, OsmesaRendersTheSameScene) {
  std::string why;
  auto ctx =
      gl::GlContext::create(gl::GlContext::Api::gl45_core, &why, gl::GlContext::Backend::osmesa);
  BRDFKIT_REQUIRE_CONTEXT(ctx, why);
  const Scene s = small("sphere_point");
  const ShadingTables t = shading_tables(s);
  expect_within_tolerance(
      compare_images(render_raster(s, t, generate_scene_shader(s)), render_reference(s, t)),
      "OSMesa");
}

TEST_F(Raster, ObjMeshMatchesTheReference) {
  Scene s = small("sphere_point");
  Object mesh;
  mesh.type = Object::Type::mesh;
  mesh.file = std::filesystem::path(BRDFKIT_TEST_FILES) / "tetrahedron.obj";
  mesh.material = "sphere";
  mesh.translate = {0, 0.3, 0};
  s.objects[0] = mesh;
  const ShadingTables t = shading_tables(s);
  const auto e =
      compare_images(render_raster(s, t, generate_scene_shader(s)), render_reference(s, t));
  expect_within_tolerance(e, "tetrahedron");
}

TEST_F(Raster, PrunedAndFullShadersRenderTheSameImage) {
  for (const auto& name : builtin_scene_names()) {
    const Scene s = small(name);
    const ShadingTables t = shading_tables(s);
    const RenderBuffers pruned = render_raster(s, t, generate_scene_shader(s));
    const RenderBuffers full = render_raster(s, t, generate_scene_shader(s, {true, {}}));
    double peak = 0, worst = 0;
    for (std::size_t i = 0; i < full.color.data.size(); ++i) {
      peak = std::max(peak, double(full.color.data[i]));
      worst = std::max(worst, std::abs(double(full.color.data[i]) - pruned.color.data[i]));
    }
    EXPECT_LE(worst, 1e-5 * peak) << name;
  }
}

TEST_F(Raster, TheImageCheckRejectsMissingShadowsAndShadowAcne) {
  const Scene s = small("sphere_point");
  const ShadingTables t = shading_tables(s);
  const RenderBuffers ref = render_reference(s, t);
  // 1. a renderer that forgets the shadow
  Scene no_shadow = s;
  no_shadow.lights[0].shadows = false;
  const ImageError e1 =
      compare_images(render_raster(no_shadow, t, generate_scene_shader(no_shadow)), ref);
  EXPECT_GT(e1.rel_rms_with_shadow_edges, 0.2) << e1.summary();
  EXPECT_GT(e1.p99, kP99) << e1.summary();
  // 2. no bias: acne on the lit floor
  Scene acne = s;
  acne.shadow.bias = 0;
  acne.shadow.slope_bias = 0;
  const ImageError e2 = compare_images(render_raster(acne, t, generate_scene_shader(acne)), ref);
  EXPECT_GT(e2.p99, kP99) << e2.summary();
  // 3. a wrong BRDF: the notes' pi denominator instead of 4
  Scene pi = s;
  pi.materials.at("sphere").params.denominator = Denominator::pi;
  const ImageError e3 = compare_images(render_raster(pi, t, generate_scene_shader(pi)), ref);
  EXPECT_GT(e3.p99, kP99) << e3.summary();
}

TEST_F(Raster, ShadowErrorFallsWithShadowMapResolution) {
  Scene s = small("sphere_point");
  const ShadingTables t = shading_tables(s);
  const RenderBuffers ref = render_reference(s, t);
  double previous = 1e300;
  for (int res : {128, 512, 2048}) {
    s.shadow.resolution = res;
    const ImageError e = compare_images(render_raster(s, t, generate_scene_shader(s)), ref);
    std::printf("shadow map %d: rel RMS incl. shadow edges %.3e\n", res,
                e.rel_rms_with_shadow_edges);
    EXPECT_LT(e.rel_rms_with_shadow_edges, previous) << res;
    previous = e.rel_rms_with_shadow_edges;
  }
}

TEST(SceneShader, EmitsOnlyWhatTheSceneNeeds) {
  Scene s = builtin_scene("sphere_point");
  s.materials.emplace("unused", s.materials.at("floor"));
  const SceneShader p = generate_scene_shader(s);
  for (const char* absent : {"bk_directional", "bk_environment", "bk_latlong", "m_unused",
                             "bk_shadow_mask", "bk_point_count"})
    EXPECT_EQ(p.fragment.find(absent), std::string::npos) << absent;
  EXPECT_NE(p.fragment.find("bk_shadow("), std::string::npos);
  EXPECT_NE(p.fragment.find("const int bk_pcf_radius = 1;"), std::string::npos);
  s.lights[0].shadows = false;
  const SceneShader q = generate_scene_shader(s);
  EXPECT_EQ(q.fragment.find("bk_shadow"), std::string::npos);
  EXPECT_EQ(q.shadow_maps, 0);
  const SceneShader full = generate_scene_shader(s, {true, {}});
  for (const char* present :
       {"bk_directional", "bk_environment", "m_unused", "bk_shadow_map7", "bk_point_count"})
    EXPECT_NE(full.fragment.find(present), std::string::npos) << present;
  // both compile to SPIR-V; for a point-light scene with a Schlick-equivalent material (the
  // plastic's Fresnel swapped for Schlick, as --max-error 0.02 does), pruning removes more than
  // half of the instructions
  Scene sp = builtin_scene("sphere_point");
  Material schlick = sp.materials.at("sphere");
  schlick.params.fresnel = FresnelType::schlick;
  schlick.params.f0 = Rgb<double>(0.04);
  const auto cp = tools::count_spirv(generate_scene_shader(sp).fragment);
  const auto cs =
      tools::count_spirv(generate_scene_shader(sp, {false, {{"sphere", schlick}}}).fragment);
  const auto cf = tools::count_spirv(generate_scene_shader(sp, {true, {}}).fragment);
  ASSERT_GT(cp.function_instructions, 0) << cp.log;
  ASSERT_GT(cf.function_instructions, 0) << cf.log;
  std::printf(
      "SPIR-V function instructions (spirv-opt -O): full %ld (%ld), pruned %ld (%ld), pruned + "
      "Schlick %ld (%ld)\n",
      cf.function_instructions, cf.optimized, cp.function_instructions, cp.optimized,
      cs.function_instructions, cs.optimized);
  // glslang's unoptimised output keeps every load and store: there the ratio is about 2; after
  // spirv-opt -O (constant folding, dead code, the fixed PCF loop unrolled) it is far larger
  EXPECT_LT(cs.function_instructions, cp.function_instructions);
  EXPECT_LT(cp.function_instructions, cf.function_instructions);
  EXPECT_GE(double(cf.function_instructions) / cs.function_instructions, 1.5);
  if (cf.optimized > 0) {
    EXPECT_GE(double(cf.optimized) / cs.optimized, 2.0);
  }
}

TEST_F(Raster, PruningStaysWithinTheBudgetOnTheImage) {
  for (const char* name : {"sphere_point", "sphere_env"}) {
    const Scene s = small(name);
    const ShadingTables t = shading_tables(s);
    const RenderBuffers full = render_raster(s, t, generate_scene_shader(s));
    for (double budget : {0.005, 0.05}) {
      const PruneResult pr = prune(s, t, full, budget);
      bool any = false;
      for (const auto& st : pr.steps) {
        if (st.accepted) {
          EXPECT_LE(st.error, budget) << st.change;
        }
        any |= st.accepted;
      }
      const auto sh = generate_scene_shader(s, {false, pr.materials});
      // the tables of the original materials do not fit the pruned shader
      if (any && s.environment) {
        EXPECT_THROW(render_raster(s, t, sh), std::invalid_argument);
      }
      const RenderBuffers pruned = render_raster(s, shading_tables(s, pr.materials), sh);
      // measured on the GPU image: max |change| / peak radiance, on the sphere (object 1)
      double peak = 0, worst = 0;
      for (int y = 0; y < full.color.height; ++y)
        for (int x = 0; x < full.color.width; ++x)
          for (int c = 0; c < 3; ++c) {
            if (full.position.at(x, y)[3] != 1.0f) continue;
            peak = std::max(peak, double(full.color.at(x, y)[c]));
            worst = std::max(worst,
                             std::abs(double(full.color.at(x, y)[c]) - pruned.color.at(x, y)[c]));
          }
      std::printf("%s, budget %.3f: %s, image error %.4f of peak\n", name, budget,
                  any ? "swaps applied" : "no swap", worst / peak);
      EXPECT_LE(worst / peak, budget + 1e-4) << name;
      if (budget == 0.05) {
        EXPECT_TRUE(any) << name;  // Schlick is within 5% for this plastic
        EXPECT_EQ(sh.fragment.find("bk_fresnel_dielectric"), std::string::npos) << name;
      } else {
        EXPECT_FALSE(any) << name;
        EXPECT_NE(sh.fragment.find("bk_fresnel_dielectric"), std::string::npos) << name;
      }
    }
  }
}

// The wide sweep (ctest -L wide): the built-in scenes at their full 320 x 240, and every shadow-map
// resolution from 128 to 4096 with each PCF size: the error must fall with resolution.
TEST_F(Raster, DISABLED_WideFullResolutionAndShadowSweep) {
  for (const auto& name : builtin_scene_names()) {
    const Scene s = builtin_scene(name);
    const ShadingTables t = shading_tables(s);
    expect_within_tolerance(
        compare_images(render_raster(s, t, generate_scene_shader(s)), render_reference(s, t)),
        name + " 320x240");
  }
  Scene s = builtin_scene("sphere_point");
  const ShadingTables t = shading_tables(s);
  const RenderBuffers ref = render_reference(s, t);
  for (int pcf : {1, 3, 5, 7}) {
    double previous = 1e300;
    for (int res : {128, 256, 512, 1024, 2048, 4096}) {
      s.shadow.resolution = res;
      s.shadow.pcf = pcf;
      const ImageError e = compare_images(render_raster(s, t, generate_scene_shader(s)), ref);
      std::printf("pcf %d, shadow map %d: rel RMS incl. shadow edges %.3e\n", pcf, res,
                  e.rel_rms_with_shadow_edges);
      EXPECT_LT(e.rel_rms_with_shadow_edges, previous) << pcf << " " << res;
      previous = e.rel_rms_with_shadow_edges;
    }
  }
}

// ---- render --compare at the settings a user picks (issue 38, part 2) ----
// check_pixels compares every covered pixel with the C++ shading at the raster's own geometry,
// within a tolerance from the pixel's own causes (float chain, float directions, GL's bilinear
// weights, a shadow map's filter reach, D's float underflow). It must pass on every built-in
// scene at every size, shadow resolution and PCF, and reject a shader whose one material has ks
// 1% high.
PixelCheck check_at(Scene s, int w, int h, const Material* emitted_ks = nullptr,
                    bool with_reference = true) {
  s.camera.width = w;
  s.camera.height = h;
  // the tables (the environment's albedo quadratures: ~1 s for material_grid) depend on the
  // scene's materials, not on its size or shadow settings: built once per scene and mutant
  static std::map<std::string, ShadingTables> cache;
  auto tables = [&](const std::string& key, const std::map<std::string, Material>& o) {
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, shading_tables(s, o)).first;
    return it->second;
  };
  const ShadingTables t = tables(s.name, {});
  std::map<std::string, Material> emitted;
  if (emitted_ks) emitted.emplace(s.objects.front().material, *emitted_ks);
  // the shader from `emitted` (the mutant), the check against the scene's own materials
  const RenderBuffers img =
      render_raster(s, emitted.empty() ? t : tables(s.name + " ks x 1.01", emitted),
                    generate_scene_shader(s, {false, emitted}));
  if (!with_reference) return check_pixels(s, t, img);
  const RenderBuffers ref = render_reference(s, t);  // for the tessellation line only
  return check_pixels(s, t, img, &ref);
}

void expect_pass(const PixelCheck& c, const std::string& tag, double max_edge_share = 1) {
  std::printf("%s: %s\n", tag.c_str(), c.summary().c_str());
  EXPECT_TRUE(c.passed()) << tag << ": " << c.summary();
  EXPECT_GT(c.pixels, 0u);
  // the shadow-edge allowance is the part of the tolerance a wrong image could hide in: at the
  // scenes' own shadow settings it stays a small share (measured 2.2 to 3.7%); a 16-texel map or a
  // 15 x 15 PCF blurs half the image, and the allowance follows
  EXPECT_LE(double(c.shadow_edge), max_edge_share * double(c.pixels)) << tag;
}

// quick: every scene at two sizes, and sphere_point at 1920 x 1080 too (material_grid at that size
// costs ~7 s, more under the sanitizers); ctest -L wide: every scene at seven sizes to 1920 x 1080
// (the sanitizer job, tests/common/sanitized.hpp: every scene at 160 x 120, and sphere_point at
// 1920 x 1080 too)
std::vector<std::pair<int, int>> quick_sizes(const std::string& scene) {
  if (test_support::kSanitized)
    return scene == "sphere_point" ? std::vector<std::pair<int, int>>{{160, 120}, {1920, 1080}}
                                   : std::vector<std::pair<int, int>>{{160, 120}};
  if (scene == "sphere_point") return {{160, 120}, {480, 360}, {1920, 1080}};
  return {{160, 120}, {480, 360}};
}
const std::vector<std::pair<int, int>> kWideSizes{{160, 120},  {320, 240},  {480, 360},  {640, 480},
                                                  {1024, 768}, {1280, 960}, {1920, 1080}};

TEST_F(Raster, EveryCoveredPixelWithinItsToleranceOnEveryBuiltInSceneAtEverySize) {
  for (const auto& name : builtin_scene_names())
    for (const auto& [w, h] : quick_sizes(name))
      expect_pass(check_at(builtin_scene(name), w, h),
                  name + " " + std::to_string(w) + "x" + std::to_string(h), 0.05);
}

TEST_F(Raster, EveryCoveredPixelWithinItsToleranceAtEveryShadowResolutionAndPcf) {
  for (int pcf : {1, 3, 7, 15})
    for (int res : {16, 256, 4096}) {
      Scene s = builtin_scene("sphere_point");
      s.shadow.pcf = pcf;
      s.shadow.resolution = res;
      expect_pass(check_at(s, 320, 240),
                  "sphere_point pcf " + std::to_string(pcf) + " shadow map " + std::to_string(res));
    }
}

void expect_ks_mutant_rejected(const std::string& name, int w, int h) {
  const Scene s = builtin_scene(name);
  Material m = s.materials.at(s.objects.front().material);
  m.params.ks *= 1.01;
  const PixelCheck c = check_at(s, w, h, &m, false);
  std::printf("%s %dx%d, ks x 1.01: %s\n", name.c_str(), w, h, c.summary().c_str());
  EXPECT_FALSE(c.passed()) << name << " " << w << "x" << h;
  EXPECT_GT(c.over, 10u) << name << " " << w << "x" << h;
}

TEST_F(Raster, ThePixelCheckRejectsOneMaterialsKsOnePercentHighAtEverySize) {
  for (const auto& name : builtin_scene_names())
    for (const auto& [w, h] : {std::pair{160, 120}, std::pair{480, 360}}) {  // wide: 7 sizes
      if (test_support::kSanitized && w > 160) continue;  // the sanitizer job: 160 x 120
      expect_ks_mutant_rejected(name, w, h);
    }
}

// wide: every size step and every shadow option the CLI takes, on every scene
TEST_F(Raster, DISABLED_WidePixelCheckAtEverySizeAndShadowOption) {
  for (const auto& name : builtin_scene_names()) {
    for (const auto& [w, h] : kWideSizes) {
      expect_pass(check_at(builtin_scene(name), w, h),
                  name + " " + std::to_string(w) + "x" + std::to_string(h), 0.05);
      expect_ks_mutant_rejected(name, w, h);
    }
    for (int pcf : {1, 3, 5, 9, 15})
      for (int res : {16, 128, 1024, 8192}) {  // the ends --shadow-res accepts
        Scene s = builtin_scene(name);
        s.shadow.pcf = pcf;
        s.shadow.resolution = res;
        expect_pass(check_at(s, 640, 480),
                    name + " 640x480 pcf " + std::to_string(pcf) + " map " + std::to_string(res));
      }
  }
}

}  // namespace
