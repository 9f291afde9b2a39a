// Numerical parity of the generated GLSL with the C++ code, on Mesa's llvmpipe (EGL, and OSMesa
// for the fallback). The (wi, wo) pairs are float textures read with texelFetch, so both sides see
// the same floats; the C++ side evaluates them in double at the material's double parameters.
//
// Tolerance, per pair and channel, from that pair alone (no term shared across pairs):
//   |f_gl - f_cpp| <= sum_j max_(s = +-1) |f(x + s K ulp(x_j) e_j) - f(x)|  +  R u |f(x)|  +
//   FLT_MIN / (cos_i cos_o)  [+ ks k FLT_MIN / (denominator cos_i cos_o) per Gaussian lobe]
// x_j are the floats the shader reads: the six direction components and the parameters it sees
// (alpha_x, alpha_y, the Gaussian's k, the Fresnel entry's parameters; kd and ks enter linearly,
// so their rounding is inside the R u term). The first term is the pair's float condition: what K
// ulp of error in each input does to f here, evaluated in double, so the bound is wide where fp32
// cannot do better (the far tail of a narrow lobe, grazing pairs, the e^-80 cut-off of D) and tight
// elsewhere. K = 8 ulp per input stands for the roundings of the intermediates that feed on it
// (half vector, tan^2, a of Smith, cos_d). R u = 64 * 2^-24 = 3.8e-6 is the shader's own chain of
// roundings on the way to f (up to ~60 float operations, GLSL's exp/sqrt/division at a few ulp) and
// the exact Lambda's rational h (4.6e-8 relative with float coefficients, under 1 u). FLT_MIN /
// (cos_i cos_o) is what D G flushed to zero at the smallest normal float becomes after the division
// by the cosines (ks F <= 1 here). Beckmann's D is 0 from e = tan^2 theta_h / alpha^2 = 80 on: a
// jump, which a pair whose e lies within R u of 80 may see on either side (cutoff_allowance). A
// check that cannot fail proves nothing: the same comparison must reject a shader returning 0, a
// constant shader and D scaled by 1 + 1e-4, for every material (run_parity).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/material.hpp"
#include "brdfkit/gl/context.hpp"
#include "brdfkit/glsl/codegen.hpp"
#include "brdfkit/montecarlo/random.hpp"
#include "gl_required.hpp"
#include "sanitized.hpp"
#include "variants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::glsl;
using namespace brdfkit::gl;

// A grid of directions (grazing included, up to 89.95 degrees) plus pairs around the specular
// peak of a lobe of width alpha, where a narrow lobe's values live.
std::vector<Pair> make_pairs(double alpha) {
  std::vector<Pair> out;
  auto push = [&](const glm::dvec3& wi, const glm::dvec3& wo) {
    if (wi.z <= 0 || wo.z <= 0) return;
    out.push_back(
        {{float(wi.x), float(wi.y), float(wi.z)}, {float(wo.x), float(wo.y), float(wo.z)}});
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
        out.push_back(
            {{float(wi.x), float(wi.y), float(wi.z)}, {float(wo.x), float(wo.y), float(wo.z)}});
      }
  montecarlo::Pcg32 rng(7, 11);
  for (int i = 0; i < 1500; ++i) {
    const double t = 3.0 * rng.next_double();  // tan(theta_h) / alpha up to 3
    const double th = std::atan(alpha * t), ph = 6.283185307 * rng.next_double();
    const glm::dvec3 h = spherical_direction(th, ph);
    const glm::dvec3 wi = spherical_direction(std::acos(std::min(1.0, rng.next_double())) * 0.999,
                                              6.283185307 * rng.next_double());
    push(wi, reflect_about(wi, h));
  }
  return out;
}

constexpr int kUlps = 8;                         // K
constexpr double kChainRoundoff = 64 * 0x1p-24;  // R u

double float_ulp(double v) {
  const float f = std::abs(static_cast<float>(v));
  return double(std::nextafter(f, std::numeric_limits<float>::infinity())) - double(f);
}

// The C++ reference and its per-pair tolerance, for one material on one set of pairs.
struct Expected {
  std::vector<Rgb<double>> f, tol;
};

// Moves parameter j (0 alpha_x, 1 alpha_y, 2 Gaussian k, 3 and 4 the Fresnel entry's parameters
// 0 and 1, as its table entry names them: eta; eta, k; f0; f0, f82_tint) by s float ulps, without
// update_derived: the shader reads k as given, whatever alpha is.
constexpr int kNudged = 5;
bool nudge_param(MaterialParams<double>& q, int j, double s) {
  auto rgb = [s](Rgb<double>& c) {
    for (int i = 0; i < 3; ++i) c[i] += s * float_ulp(c[i]);
  };
  const bool ct = q.model == Model::cook_torrance;
  switch (j) {
    case 0:
      if (!ct) return false;
      q.alpha_x += s * float_ulp(q.alpha_x);
      return true;
    case 1:
      if (!ct) return false;
      q.alpha_y += s * float_ulp(q.alpha_y);
      return true;
    case 2:
      if (!ct || q.distribution != Distribution::gaussian) return false;
      q.gaussian_k += s * float_ulp(q.gaussian_k);
      return true;
    case 3:
    case 4:
      if (const ParamSpec* spec = term(q.fresnel).params[static_cast<std::size_t>(j - 3)];
          ct && spec) {
        rgb(*q.colour(spec->json));
        return true;
      }
      return false;
    default:
      return false;
  }
}

// Fatal failure (and a partial result) when the C++ reference or a nudged twin is not finite.
void expected_values(const Material& m, const std::vector<Pair>& pairs, Expected& out) {
  out.f.assign(pairs.size(), Rgb<double>(0));
  out.tol.assign(pairs.size(), Rgb<double>(0));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    double x[6] = {p.wi[0], p.wi[1], p.wi[2], p.wo[0], p.wo[1], p.wo[2]};
    auto eval = [&](const Material& q, const double* v) {
      return eval_material(q, glm::dvec3(v[0], v[1], v[2]), glm::dvec3(v[3], v[4], v[5]));
    };
    const Rgb<double> f = eval(m, x);
    for (int c = 0; c < 3; ++c)
      ASSERT_TRUE(std::isfinite(f[c])) << m.name << " (" << describe(m.params)
                                       << "): C++ reference " << f[c] << " at pair " << i;
    Rgb<double> sens(0);
    auto add = [&](const Rgb<double>& a, const Rgb<double>& b, Rgb<double>& worst) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(a[c]) && std::isfinite(b[c]))
            << m.name << ": nudged reference not finite at pair " << i;
        worst[c] = std::max({worst[c], std::abs(a[c] - f[c]), std::abs(b[c] - f[c])});
      }
    };
    for (int j = 0; j < 6; ++j) {
      const double x0 = x[j], d = kUlps * float_ulp(x0);
      x[j] = x0 + d;
      const Rgb<double> up = eval(m, x);
      x[j] = x0 - d;
      const Rgb<double> down = eval(m, x);
      x[j] = x0;
      Rgb<double> w(0);
      add(up, down, w);
      if (::testing::Test::HasFatalFailure()) return;
      sens += w;
    }
    // every lobe's parameters (lobe 0: m.params, then m.lobes)
    for (std::size_t l = 0; l <= m.lobes.size(); ++l)
      for (int j = 0; j < kNudged; ++j) {
        Material up = m, down = m;
        if (!nudge_param(l == 0 ? up.params : up.lobes[l - 1], j, kUlps)) continue;
        nudge_param(l == 0 ? down.params : down.lobes[l - 1], j, -kUlps);
        Rgb<double> w(0);
        add(eval(up, x), eval(down, x), w);
        if (::testing::Test::HasFatalFailure()) return;
        sens += w;
      }
    // llvmpipe flushes results below FLT_MIN to zero. A product D G flushed there loses at most
    // FLT_MIN / (cos_i cos_o) of f (ks F <= 1). The Gaussian D, k exp(-(theta / alpha)^2), has no
    // cut-off: its exp(-t^2) alone may fall below FLT_MIN and be flushed before k multiplies it,
    // which loses up to ks_c k FLT_MIN / (denominator cos_i cos_o) of f (F, G <= 1), per lobe.
    const double cos_product = x[2] * x[5];
    Rgb<double> underflow(0);
    if (x[2] > 0 && x[5] > 0) {
      const double fmin = double(std::numeric_limits<float>::min());
      for (int c = 0; c < 3; ++c) underflow[c] = fmin / cos_product;
      for (std::size_t l = 0; l <= m.lobes.size(); ++l) {
        const MaterialParams<double>& q = l == 0 ? m.params : m.lobes[l - 1];
        if (q.model != Model::cook_torrance || q.distribution != Distribution::gaussian) continue;
        const double den = q.denominator == Denominator::pi ? core::kPi : 4.0;
        for (int c = 0; c < 3; ++c)
          underflow[c] += q.ks[c] * q.gaussian_k * fmin / (den * cos_product);
      }
    }
    out.f[i] = f;
    for (int c = 0; c < 3; ++c)
      out.tol[i][c] = sens[c] + kChainRoundoff * std::abs(f[c]) + underflow[c];
  }
}

// The one comparison every GL result goes through, the real shaders' and the mutants' alike.
struct Verdict {
  std::size_t failed = 0, pairs = 0;
  double worst = 0;  // max over pairs and channels of |error| / tolerance (inf: nonzero error where
                     // tol = 0, or not finite)
  std::string where;
  void merge(const Verdict& v) {
    failed += v.failed;
    pairs += v.pairs;
    if (where.empty() || v.worst > worst) {
      worst = v.worst;
      where = v.where;
    }
  }
  double failed_fraction() const { return pairs ? double(failed) / double(pairs) : 0.0; }
};

Verdict judge(const Material& m, const std::vector<Pair>& pairs, const Expected& e,
              const std::vector<float>& gl, const std::string& tag) {
  Verdict v;
  v.pairs = pairs.size();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    bool bad = false;
    for (int c = 0; c < 3; ++c) {
      const double g = gl[4 * i + static_cast<std::size_t>(c)], r = e.f[i][c], t = e.tol[i][c],
                   err = std::abs(g - r);
      const double ratio = !std::isfinite(g) ? HUGE_VAL
                           : err == 0        ? 0.0
                           : t > 0           ? err / t
                                             : HUGE_VAL;
      bad = bad || !(ratio <= 1.0);
      if (ratio > v.worst || v.where.empty()) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%s %s (%s) pair %zu ch %d: gl %.9g cpp %.9g tol %.3g (%.2g relative)",
                      tag.c_str(), m.name.c_str(), describe(m.params).c_str(), i, c, g, r, t,
                      r != 0 ? t / std::abs(r) : 0.0);
        v.worst = std::max(v.worst, ratio);
        v.where = buf;
      }
    }
    v.failed += bad;
  }
  return v;
}

std::string version_line(Target target) {
  switch (target) {
    case Target::es300:
      return "#version 300 es";
    case Target::glsl450:
      return "#version 450 core";
    default:
      return "#version 330 core";
  }
}

// The library evaluated on the pairs: baked, or through the material's uniform block (at 450
// the block sits at the binding the shader declares, first_binding = 2, not one the harness
// assigns).
std::vector<float> run_library(const Material& m, Target target, Interface iface,
                               const std::vector<Pair>& pairs, const std::string& mutate_from = "",
                               const std::string& mutate_to = "") {
  Options o;
  o.target = target;
  o.interface = iface;
  o.version_line = false;
  o.first_binding = 2;
  std::string lib = generate_library({m}, o);
  if (!mutate_from.empty()) {
    const auto at = lib.find(mutate_from);
    if (at == std::string::npos)
      throw std::logic_error("mutant: no \"" + mutate_from + "\" in the library of " + m.name);
    lib.replace(at, mutate_from.size(), mutate_to);
  }
  std::vector<UniformBlock> blocks;
  if (iface == Interface::uniforms)
    blocks.push_back({uniform_block_name(m), uniform_block(m),
                      target == Target::glsl450 ? o.first_binding : -1});
  return evaluate_pairs(version_line(target), lib, "vec4(" + entry_point(m) + "(wi, wo), 1.0)",
                        pairs, blocks);
}

// The median of the nonzero reference values of all materials: the constant mutant's value.
double median_value(const std::vector<Expected>& es) {
  std::vector<double> v;
  for (const auto& e : es)
    for (const auto& f : e.f)
      for (int c = 0; c < 3; ++c)
        if (f[c] > 0) v.push_back(f[c]);
  if (v.empty()) return 1.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Every variant at each alpha, baked and through uniforms, against C++. The mutants go through
// the same judge and must be rejected for every material: a shader returning 0 and one returning
// a constant (the median nonzero f of all materials at that alpha), each rendered once per alpha
// (their output does not depend on the material), and at d_mutant_alphas each material's own
// library with D * (1 + 1e-4) (a compile per material, hence not at every alpha).
void run_parity(GlContext::Api api, Target target, const std::vector<double>& alphas,
                const std::vector<double>& d_mutant_alphas) {
  std::string why;
  auto ctx = GlContext::create(api, &why);
  BRDFKIT_REQUIRE_CONTEXT(ctx, why);
  std::printf("GL: %s; GLSL %s\n", ctx->renderer().c_str(), to_string(target).c_str());
  const std::string version = version_line(target);
  for (double alpha : alphas) {
    const auto pairs = make_pairs(alpha);
    const auto mats = test_support::glsl_variants({alpha});
    std::vector<Expected> es(mats.size());
    for (std::size_t k = 0; k < mats.size(); ++k) {
      expected_values(mats[k], pairs, es[k]);
      if (::testing::Test::HasFatalFailure()) return;
    }
    const float c = static_cast<float>(median_value(es));
    const auto zero = evaluate_pairs(version, "", "vec4(0.0)", pairs);
    const auto constant = evaluate_pairs(version, "uniform float bk_c;\n", "vec4(vec3(bk_c), 1.0)",
                                         pairs, {}, {{"bk_c", {c}}});
    const bool d_mutant =
        std::find(d_mutant_alphas.begin(), d_mutant_alphas.end(), alpha) != d_mutant_alphas.end();
    Verdict real, v_zero, v_constant, v_d;
    for (std::size_t k = 0; k < mats.size(); ++k) {
      const Material& m = mats[k];
      const Expected& e = es[k];
      for (Interface iface : {Interface::baked, Interface::uniforms}) {
        const Verdict v = judge(m, pairs, e, run_library(m, target, iface, pairs),
                                iface == Interface::baked ? "baked" : "uniforms");
        EXPECT_EQ(v.failed, 0u) << v.failed << " of " << v.pairs
                                << " pairs out of tolerance; worst: " << v.where;
        real.merge(v);
      }
      const Verdict z = judge(m, pairs, e, zero, "zero mutant");
      EXPECT_GT(z.failed, 0u) << "a shader returning 0 passes for " << m.name;
      v_zero.merge(z);
      const Verdict k_ = judge(m, pairs, e, constant, "constant mutant");
      EXPECT_GT(k_.failed, 0u) << "a shader returning " << c << " passes for " << m.name;
      v_constant.merge(k_);
      if (d_mutant && m.params.model == Model::cook_torrance) {
        const Verdict d = judge(m, pairs, e,
                                run_library(m, target, Interface::baked, pairs,
                                            "  float D = ", "  float D = 1.0001 * "),
                                "D mutant");
        EXPECT_GT(d.failed, 0u) << "D * (1 + 1e-4) passes for " << m.name;
        v_d.merge(d);
      }
    }
    std::printf("alpha %.3g: %zu pairs x 2 interfaces, worst error / tolerance = %.3f  [%s]\n",
                alpha, pairs.size(), real.worst, real.where.c_str());
    std::printf("  mutants rejected on: zero %.1f%%, constant (%.3g) %.1f%% of (material, pair)",
                100 * v_zero.failed_fraction(), double(c), 100 * v_constant.failed_fraction());
    if (d_mutant)
      std::printf(", D * (1 + 1e-4) %.1f%% of (Cook-Torrance material, pair)",
                  100 * v_d.failed_fraction());
    std::printf("\n");
  }
}

// A non-finite C++ reference is a failure, never a skipped pair (no GL needed). The material
// is made bad after parsing, which would reject it.
void expected_values_with_nan_ks() {
  Material m = test_support::glsl_variants({0.1})[0];
  m.params.ks = Rgb<double>(std::numeric_limits<double>::quiet_NaN());
  Expected e;
  expected_values(m, {Pair{{0.0f, 0.6f, 0.8f}, {0.6f, 0.0f, 0.8f}}}, e);
}
TEST(GlParityJudge, NonFiniteReferenceIsAFailure) {
  EXPECT_FATAL_FAILURE(expected_values_with_nan_ks(), "C++ reference nan");
}

class GlParity : public ::testing::Test {};

// In the sanitizer build (sanitized.hpp) 330 runs at alpha 0.2 only and ES 3.0 at 0.3: the same
// shaders, materials, interfaces and mutants at one roughness (Mesa compiles every shader again
// there, with its disk cache off: 34 s of the 330 test's 78 s even in Release).
TEST_F(GlParity, Gl45CoreRunsGlsl330) {
  if (test_support::kSanitized)
    run_parity(GlContext::Api::gl45_core, Target::glsl330, {0.2}, {0.2});
  else
    run_parity(GlContext::Api::gl45_core, Target::glsl330, {0.01, 0.05, 0.2, 1.0}, {0.01, 0.2});
}

// 450 on GL (the Vulkan build of the same source is checked by glslangValidator -V): the uniform
// block at the binding the shader declares
TEST_F(GlParity, Gl45CoreRunsGlsl450) {
  run_parity(GlContext::Api::gl45_core, Target::glsl450, {0.05}, {});
}

TEST_F(GlParity, Gles32RunsGlslEs300) {
  if (test_support::kSanitized)
    run_parity(GlContext::Api::gles32, Target::es300, {0.3}, {});
  else
    run_parity(GlContext::Api::gles32, Target::es300, {0.01, 0.3}, {});
}

// Disney's BRDF Explorer (wdas/brdf) runs a .brdf by splicing it into its shader templates
// (src/shaderTemplates/*.frag, "#version 410"): one `uniform float|bool|vec3 <name>;` per
// parameter at ::INSERT_UNIFORMS_HERE::, the ::begin shader text at ::INSERT_BRDF_FUNCTION_HERE::,
// and every uniform set to its parameter's value read into a float (BRDFBase::loadBRDF,
// processParameterLine, adjustShaderPreRender). This harness does the same, with a main() that
// calls BRDF on the pairs in a permuted frame (N = -y, X = x, Y = z: the dot products are exact).
struct ExplorerFile {
  struct Slider {
    std::string name;
    float min, max, value;
  };
  std::string uniforms, shader;
  std::vector<Uniform> values;  // every parameter at its default, as the Explorer sets it
  std::vector<Slider> sliders;
};

void parse_explorer(const std::string& file, ExplorerFile& out) {
  ASSERT_EQ(file.rfind("analytic\n", 0), 0u) << file;
  const auto pa = file.find("::begin parameters\n"), pb = file.find("::end parameters\n");
  const auto sa = file.find("::begin shader\n"), sb = file.find("::end shader\n");
  ASSERT_TRUE(pa != std::string::npos && pb != std::string::npos && pa < pb &&
              sa != std::string::npos && sb != std::string::npos && pb < sa && sa < sb)
      << file;
  out.shader = file.substr(sa + 15, sb - sa - 15);
  std::istringstream params(file.substr(pa + 19, pb - pa - 19));
  std::string line;
  while (std::getline(params, line)) {
    std::istringstream ls(line);
    std::string kind, name;
    ls >> kind >> name;
    if (kind == "float") {
      ExplorerFile::Slider sl{name, 0, 0, 0};
      ASSERT_TRUE(ls >> sl.min >> sl.max >> sl.value) << line;
      out.uniforms += "uniform float " + name + ";\n";
      out.values.push_back({name, {sl.value}});
      out.sliders.push_back(sl);
    } else if (kind == "color") {
      float r, g, b;
      ASSERT_TRUE(ls >> r >> g >> b) << line;
      out.uniforms += "uniform vec3 " + name + ";\n";
      out.values.push_back({name, {r, g, b}});
    } else {
      FAIL() << "a parameter line brdfkit does not write: \"" << line << "\"";
    }
  }
}

// The material with its alphas moved (a slider), derived terms (the Gaussian's k) recomputed.
Material with_alpha(Material m, double ax, double ay) {
  m.params.alpha_x = ax;
  m.params.alpha_y = ay;
  update_derived(m.params);
  return m;
}

std::vector<float> run_explorer(const ExplorerFile& f, const std::vector<Pair>& pairs,
                                const std::vector<Uniform>& values) {
  return evaluate_pairs("#version 410", f.uniforms + f.shader,
                        "vec4(BRDF(vec3(wi.x, -wi.z, wi.y), vec3(wo.x, -wo.z, wo.y), vec3(0.0, "
                        "-1.0, 0.0), vec3(1.0, 0.0, 0.0), "
                        "vec3(0.0, 0.0, 1.0)), 1.0)",
                        pairs, {}, values);
}

// Every variant's .brdf inside the Explorer's template on the GL 4.5 context, against C++: at
// the defaults (alpha 0.3), and with the alpha slider moved to 0.02 and to 2.5 (beyond the old
// slider's end at 1), against C++ at those alphas. A baked Gaussian k fails the moved slider.
TEST(BrdfExplorer, RunsInTheExplorerTemplateAndFollowsTheSlider) {
  std::string why;
  auto ctx = GlContext::create(GlContext::Api::gl45_core, &why);
  BRDFKIT_REQUIRE_CONTEXT(ctx, why);
  const double alpha = 0.3, moves[] = {0.02, 2.5};  // the default, and where the slider goes
  const auto pairs = make_pairs(alpha);
  Verdict at_default, at_moved[2];
  // the sanitizer build (sanitized.hpp) moves the slider on the first isotropic and the first
  // anisotropic Cook-Torrance variant only (each run compiles a program, and every variant sets
  // its slider through the same code); every variant still runs at its defaults
  bool moved_iso = false, moved_aniso = false;
  for (const auto& m : test_support::glsl_variants({alpha})) {
    ExplorerFile f;
    parse_explorer(generate_brdf_explorer(m), f);
    ASSERT_FALSE(::testing::Test::HasFatalFailure()) << m.name;
    Expected e;
    expected_values(m, pairs, e);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const Verdict v = judge(m, pairs, e, run_explorer(f, pairs, f.values), ".brdf at defaults");
    EXPECT_EQ(v.failed, 0u) << v.where;
    at_default.merge(v);
    if (m.params.model != Model::cook_torrance) continue;
    bool& moved = m.params.isotropic() ? moved_iso : moved_aniso;
    if (test_support::kSanitized && moved) continue;
    moved = true;
    for (int i = 0; i < 2; ++i) {
      // the slider: the Explorer sets the alpha uniform(s), nothing else changes
      const double ratio = m.params.alpha_y / m.params.alpha_x;
      const float ax = static_cast<float>(moves[i]), ay = static_cast<float>(moves[i] * ratio);
      const Material mm = with_alpha(m, ax, ay);
      std::vector<Uniform> values = f.values;
      int set = 0;
      for (auto& u : values) {
        if (u.name == "alpha" || u.name == "alpha_x") u.value = {ax}, ++set;
        if (u.name == "alpha_y") u.value = {ay}, ++set;
      }
      ASSERT_EQ(set, m.params.isotropic() ? 1 : 2) << m.name << ": no alpha slider";
      const auto moved_pairs = make_pairs(moves[i]);
      Expected em;
      expected_values(mm, moved_pairs, em);
      ASSERT_FALSE(::testing::Test::HasFatalFailure());
      const Verdict w =
          judge(mm, moved_pairs, em, run_explorer(f, moved_pairs, values), ".brdf, slider moved");
      EXPECT_EQ(w.failed, 0u) << w.where;
      at_moved[i].merge(w);
    }
  }
  std::printf(".brdf alpha %.3g: worst error / tolerance %.3f [%s]\n", alpha, at_default.worst,
              at_default.where.c_str());
  for (int i = 0; i < 2; ++i)
    std::printf(".brdf slider moved %.3g -> %.3g: worst error / tolerance %.3f [%s]\n", alpha,
                moves[i], at_moved[i].worst, at_moved[i].where.c_str());
}

// The Explorer reads each number into a float: each must come back as the float of the
// material's value (9 significant digits), including values with more digits than the old 6;
// every alpha slider spans brdfkit's whole alpha range.
TEST(BrdfExplorer, ParametersRoundTripAndSlidersSpanTheAlphaRange) {
  std::vector<Material> mats = test_support::glsl_variants({0.3});
  mats.push_back(parse_material(
      R"({"name":"digits","model":"cook_torrance","distribution":"beckmann","alpha_x":0.0123456789,
    "alpha_y":0.987654321,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.123456789,1.23456789,2.34567891],
    "k":[3.45678912,4.56789123,5.67891234]},"kd":[0.0987654321,0.123456789,0.00123456789],"ks":[0.876543219,0.765432198,0.654321987]})",
      "digits.json"));
  mats.push_back(parse_material(
      R"({"name":"gdigits","model":"cook_torrance","distribution":"gaussian","alpha":76.5432198,
    "masking":"v_cavity","fresnel":{"type":"schlick","f0":[0.0312345678,0.5,0.912345678]},"kd":0})",
      "gdigits.json"));
  for (const auto& m : mats) {
    ExplorerFile f;
    parse_explorer(generate_brdf_explorer(m), f);
    ASSERT_FALSE(::testing::Test::HasFatalFailure()) << m.name;
    const auto& p = m.params;
    auto expect = [&](const std::string& name, std::vector<double> want) {
      const auto it = std::find_if(f.values.begin(), f.values.end(),
                                   [&](const Uniform& u) { return u.name == name; });
      ASSERT_NE(it, f.values.end()) << m.name << ": no parameter " << name;
      ASSERT_EQ(it->value.size(), want.size()) << name;
      for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_EQ(it->value[i], static_cast<float>(want[i]))
            << m.name << " " << name << "[" << i << "]";
    };
    auto rgb = [](const Rgb<double>& c) { return std::vector<double>{c.x, c.y, c.z}; };
    const bool ct = p.model == Model::cook_torrance;
    if (!ct || p.kd != Rgb<double>(0)) expect("kd", rgb(p.kd));
    if (!ct) continue;
    expect("ks", rgb(p.ks));
    if (p.isotropic())
      expect("alpha", {p.alpha_x});
    else
      expect("alpha_x", {p.alpha_x}), expect("alpha_y", {p.alpha_y});
    if (p.fresnel == FresnelType::dielectric || p.fresnel == FresnelType::conductor)
      expect("eta", rgb(p.eta));
    if (p.fresnel == FresnelType::conductor) expect("k", rgb(p.k));
    if (p.fresnel == FresnelType::schlick) expect("f0", rgb(p.f0));
    std::size_t sliders = 0;
    for (const MaterialParams<double>& l : lobes_of(m)) sliders += l.isotropic() ? 1 : 2;
    ASSERT_EQ(f.sliders.size(), sliders) << m.name;
    for (std::size_t i = 0; i < m.lobes.size(); ++i) {  // a further lobe's, suffixed _2, ...
      const MaterialParams<double>& l = m.lobes[i];
      const std::string sx = "_" + std::to_string(i + 2);
      expect("ks" + sx, rgb(l.ks));
      if (l.isotropic()) expect("alpha" + sx, {l.alpha_x});
      if (l.fresnel == FresnelType::schlick) expect("f0" + sx, rgb(l.f0));
      if (l.fresnel == FresnelType::conductor) expect("k" + sx, rgb(l.k));
    }
    for (const auto& sl : f.sliders) {
      EXPECT_EQ(sl.min, static_cast<float>(kMinAlpha)) << m.name << " " << sl.name;
      EXPECT_EQ(sl.max, static_cast<float>(kMaxAlpha)) << m.name << " " << sl.name;
    }
  }
}

// The README says EGL and OSMesa give the same numbers: every variant at alpha = 0.01 (the
// narrowest lobe of the quick suite), baked, through each backend, compared bit for bit;
// OSMesa's results also go through the parity judge, so the fallback is held to the same
// tolerance as EGL. Under BRDFKIT_REQUIRE_GL=1 both backends must exist.
TEST(GlBackends, EglAndOsmesaGiveBitIdenticalNumbers) {
  const auto pairs = make_pairs(0.01);
  const auto mats = test_support::glsl_variants({0.01});
  std::vector<std::vector<float>> out[2];
  const GlContext::Backend backends[2] = {GlContext::Backend::egl, GlContext::Backend::osmesa};
  for (int b = 0; b < 2; ++b) {
    std::string why;
    auto ctx = GlContext::create(GlContext::Api::gl45_core, &why, backends[b]);
    BRDFKIT_REQUIRE_CONTEXT(ctx, why);
    ASSERT_EQ(ctx->backend(), backends[b]);
    std::printf("GL: %s\n", ctx->renderer().c_str());
    for (const auto& m : mats)
      out[b].push_back(run_library(m, Target::glsl330, Interface::baked, pairs));
  }
  std::size_t values = 0, differ = 0;
  std::int64_t max_ulps = 0;
  for (std::size_t r = 0; r < out[0].size(); ++r)
    for (std::size_t i = 0; i < out[0][r].size(); ++i) {
      const auto a = std::bit_cast<std::int32_t>(out[0][r][i]),
                 b = std::bit_cast<std::int32_t>(out[1][r][i]);
      ++values;
      if (a != b) {
        ++differ;
        max_ulps = std::max(max_ulps, std::abs(std::int64_t(a) - std::int64_t(b)));
      }
    }
  std::printf("EGL vs OSMesa: %zu of %zu floats differ (at most %lld ulp)\n", differ, values,
              static_cast<long long>(max_ulps));
  EXPECT_EQ(differ, 0u);
  for (std::size_t k = 0; k < mats.size(); ++k) {
    Expected e;
    expected_values(mats[k], pairs, e);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const Verdict v = judge(mats[k], pairs, e, out[1][k], "OSMesa");
    EXPECT_EQ(v.failed, 0u) << v.where;
  }
}

// The world-space wrapper: the same values as the local function after the frame change.
TEST_F(GlParity, WorldWrapperMatchesLocalFrame) {
  std::string why;
  auto ctx = GlContext::create(GlContext::Api::gl45_core, &why);
  BRDFKIT_REQUIRE_CONTEXT(ctx, why);
  const Material m = test_support::glsl_variants({0.3})[3];
  Options o;
  o.version_line = false;
  const std::string lib = generate_library({m}, o);
  const auto pairs = make_pairs(0.3);
  // a right-handed world frame T = x, B = z, N = T x B = -y
  const std::string expr = "vec4(" + entry_point(m) +
                           "_world(vec3(wi.x, -wi.z, wi.y), vec3(wo.x, -wo.z, wo.y), vec3(0.0, "
                           "-1.0, 0.0), vec3(1.0, 0.0, 0.0), "
                           "vec3(0.0, 0.0, 1.0)), 1.0)";
  const auto world = evaluate_pairs("#version 330 core", lib, expr, pairs);
  const auto local =
      evaluate_pairs("#version 330 core", lib, "vec4(" + entry_point(m) + "(wi, wo), 1.0)", pairs);
  for (std::size_t i = 0; i < world.size(); ++i)
    ASSERT_NEAR(world[i], local[i], 1e-5 * std::abs(local[i]) + 1e-6) << i;
}

}  // namespace

namespace {
// The wide sweep (ctest -L wide): thirteen alphas from 0.01 to 1, every target.
TEST_F(GlParity, DISABLED_WideAlphaSweep) {
  const std::vector<double> alphas = {0.01, 0.015, 0.02, 0.03, 0.05, 0.07, 0.1,
                                      0.15, 0.2,   0.3,  0.5,  0.7,  1.0};
  run_parity(GlContext::Api::gl45_core, Target::glsl330, alphas, alphas);
  run_parity(GlContext::Api::gl45_core, Target::glsl450, alphas, alphas);
  run_parity(GlContext::Api::gles32, Target::es300, alphas, alphas);
}
}  // namespace
