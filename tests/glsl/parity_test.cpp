// Numerical parity of the generated GLSL with the C++ code, on Mesa's llvmpipe through EGL.
// The (wi, wo) pairs are float textures read with texelFetch, so both sides see the same
// floats; the C++ side evaluates them in double. Tolerance, per channel:
//   |f_gl - f_cpp| <= 1e-5 * |f_cpp| + floor,   floor = 1e-6 * max f_cpp of that material.
// The floor exists because fp32 cannot carry the far tail of a narrow lobe: at alpha = 0.01 the
// exponent of D reaches -80, where one ulp of tan^2 is a 1e-5 change of D. Every value above the
// floor must meet the relative bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/material.hpp"
#include "brdfkit/glsl/codegen.hpp"
#include "brdfkit/glsl/gl_context.hpp"
#include "brdfkit/montecarlo/random.hpp"
#include "variants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::glsl;

constexpr double kRel = 1e-5;
constexpr double kFloor = 1e-6;

// A grid of directions (grazing included, up to 89.95 degrees) plus pairs around the specular
// peak of a lobe of width alpha, where a narrow lobe's values live.
std::vector<Pair> make_pairs(double alpha) {
  std::vector<Pair> out;
  auto push = [&](const glm::dvec3& wi, const glm::dvec3& wo) {
    if (wi.z <= 0 || wo.z <= 0) return;
    out.push_back({{float(wi.x), float(wi.y), float(wi.z)}, {float(wo.x), float(wo.y), float(wo.z)}});
  };
  const double thetas[] = {0.0, 0.2, 0.6, 1.0, 1.3, 1.5, 1.56, 1.5699};
  for (double ti : thetas)
    for (double to : thetas)
      for (double dphi : {0.0, 0.7, 2.0, 3.14159})
        push(spherical_direction(ti, 0.3), spherical_direction(to, 0.3 + dphi));
  // at and below the horizon: f must be exactly 0 on both sides
  for (double tb : {1.5707963267948966, 1.58, 2.0, 3.0})
    for (double ta : {0.0, 0.7, 1.5})
      for (int swap = 0; swap < 2; ++swap) {
        const glm::dvec3 a = spherical_direction(ta, 0.4), b = spherical_direction(tb, 2.0);
        const glm::dvec3& wi = swap ? b : a;
        const glm::dvec3& wo = swap ? a : b;
        out.push_back({{float(wi.x), float(wi.y), float(wi.z)}, {float(wo.x), float(wo.y), float(wo.z)}});
      }
  montecarlo::Pcg32 rng(7, 11);
  for (int i = 0; i < 1500; ++i) {
    const double t = 3.0 * rng.next_double();  // tan(theta_h) / alpha up to 3
    const double th = std::atan(alpha * t), ph = 6.283185307 * rng.next_double();
    const glm::dvec3 h = spherical_direction(th, ph);
    const glm::dvec3 wi = spherical_direction(std::acos(std::min(1.0, rng.next_double())) * 0.999, 6.283185307 * rng.next_double());
    push(wi, reflect_about(wi, h));
  }
  return out;
}

struct Worst {
  double excess = 0;  // max of |err| / (rel |ref| + floor)
  std::string where;
};

void compare(const Material& m, const std::vector<Pair>& pairs, const std::vector<float>& gl, Worst& worst, const std::string& tag) {
  std::vector<Rgb<double>> ref(pairs.size());
  Rgb<double> peak(0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const glm::dvec3 wi(p.wi[0], p.wi[1], p.wi[2]), wo(p.wo[0], p.wo[1], p.wo[2]);
    ref[i] = eval_material(m.params, wi, wo);
    for (int c = 0; c < 3; ++c) peak[c] = std::max(peak[c], ref[i][c]);
  }
  for (std::size_t i = 0; i < pairs.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double g = gl[4 * i + static_cast<std::size_t>(c)], r = ref[i][c];
      ASSERT_TRUE(std::isfinite(g)) << tag << " " << m.name << " pair " << i << " channel " << c;
      const double excess = std::abs(g - r) / (kRel * std::abs(r) + kFloor * peak[c] + 1e-300);
      if (excess > worst.excess) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s %s (%s) pair %zu ch %d: gl %.9g cpp %.9g peak %.3g", tag.c_str(), m.name.c_str(),
                      describe(m.params).c_str(), i, c, g, r, peak[c]);
        worst = {excess, buf};
      }
    }
}

class GlParity : public ::testing::Test {};

void run_parity(GlContext::Api api, Target target, const std::vector<double>& alphas,
                GlContext::Backend backend = GlContext::Backend::automatic) {
  std::string why;
  auto ctx = GlContext::create(api, &why, backend);
  if (!ctx) GTEST_SKIP() << "no headless GL context (" << why << "); install libegl-mesa0 libgl1-mesa-dri libosmesa6";
  std::printf("GL: %s\n", ctx->renderer().c_str());
  const std::string version = target == Target::es300 ? "#version 300 es" : "#version 330 core";
  for (double alpha : alphas) {
    const auto pairs = make_pairs(alpha);
    Worst worst;
    for (const auto& m : test_support::glsl_variants({alpha}))
      for (Interface iface : {Interface::baked, Interface::uniforms}) {
        Options o;
        o.target = target;
        o.interface = iface;
        o.version_line = false;
        std::vector<std::pair<std::string, std::vector<float>>> blocks;
        if (iface == Interface::uniforms) blocks.push_back({uniform_block_name(m), uniform_block(m)});
        const auto gl = evaluate_pairs(version, generate_library({m}, o), "vec4(" + entry_point(m) + "(wi, wo), 1.0)", pairs, blocks);
        compare(m, pairs, gl, worst, iface == Interface::baked ? "baked" : "uniforms");
        if (::testing::Test::HasFatalFailure()) return;
      }
    std::printf("alpha %.3g: %zu pairs, worst error / tolerance = %.3f  [%s]\n", alpha, pairs.size(), worst.excess, worst.where.c_str());
    EXPECT_LE(worst.excess, 1.0) << worst.where;
  }
}

TEST_F(GlParity, Gl45CoreRunsGlsl330) { run_parity(GlContext::Api::gl45_core, Target::glsl330, {0.01, 0.05, 0.2, 1.0}); }

TEST_F(GlParity, Gles32RunsGlslEs300) { run_parity(GlContext::Api::gles32, Target::es300, {0.01, 0.3}); }

// The fallback: the same numbers through OSMesa (GL 4.5 core, loaded at run time).
TEST_F(GlParity, OsmesaFallbackRunsGlsl330) {
  run_parity(GlContext::Api::gl45_core, Target::glsl330, {0.01}, GlContext::Backend::osmesa);
}

// The world-space wrapper: the same values as the local function after the frame change.
TEST_F(GlParity, WorldWrapperMatchesLocalFrame) {
  std::string why;
  auto ctx = GlContext::create(GlContext::Api::gl45_core, &why);
  if (!ctx) GTEST_SKIP() << "no EGL/Mesa context (" << why << ")";
  const Material m = test_support::glsl_variants({0.3})[3];
  Options o;
  o.version_line = false;
  const std::string lib = generate_library({m}, o);
  const auto pairs = make_pairs(0.3);
  // a right-handed world frame T = x, B = z, N = T x B = -y
  const std::string expr = "vec4(" + entry_point(m) +
                           "_world(vec3(wi.x, -wi.z, wi.y), vec3(wo.x, -wo.z, wo.y), vec3(0.0, -1.0, 0.0), vec3(1.0, 0.0, 0.0), "
                           "vec3(0.0, 0.0, 1.0)), 1.0)";
  const auto world = evaluate_pairs("#version 330 core", lib, expr, pairs);
  const auto local = evaluate_pairs("#version 330 core", lib, "vec4(" + entry_point(m) + "(wi, wo), 1.0)", pairs);
  for (std::size_t i = 0; i < world.size(); ++i)
    ASSERT_NEAR(world[i], local[i], 1e-5 * std::abs(local[i]) + 1e-6) << i;
}

}  // namespace

namespace {
// The wide sweep (ctest -L wide): thirteen alphas from 0.01 to 1, on both APIs.
TEST_F(GlParity, DISABLED_WideAlphaSweep) {
  const std::vector<double> alphas = {0.01, 0.015, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1.0};
  run_parity(GlContext::Api::gl45_core, Target::glsl330, alphas);
  run_parity(GlContext::Api::gles32, Target::es300, alphas);
}
}  // namespace
