// glslangValidator accepts every target for every model variant, ES validated as ES; the
// generated interface is checked by reflection (-l -q); only the terms a material uses appear.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "brdfkit/glsl/codegen.hpp"
#include "sanitized.hpp"
#include "temp.hpp"
#include "variants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::glsl;

struct ToolRun {
  int rc;
  std::string out;
};

ToolRun validate(const std::string& source, const std::string& args, const std::string& name) {
  const auto file = brdfkit::test_support::temp_path(name + ".frag"),
             log = brdfkit::test_support::temp_path(name + ".log");
  std::ofstream(file) << source;
  const std::string cmd = std::string(GLSLANG_VALIDATOR) + " " + args + " " + file.string() +
                          " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {rc, s.str()};
}

// A fragment stage that calls every entry point, for linking and SPIR-V.
std::string with_main(const std::string& lib, const std::vector<Material>& mats) {
  std::string s =
      lib + "\nlayout(location = 0) out vec4 bk_out;\nvoid main() {\n  vec3 f = vec3(0.0);\n";
  for (const auto& m : mats)
    s += "  f += " + entry_point(m) + "(vec3(0.0, 0.6, 0.8), vec3(0.6, 0.0, 0.8)) + " +
         entry_point(m) +
         "_world(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, "
         "0.0), vec3(0.0, 1.0, 0.0));\n";
  return s + "  bk_out = vec4(f, 1.0);\n}\n";
}

TEST(GlslValidation, EveryTargetAndInterfaceForEveryVariant) {
  const std::vector<Material> mats = test_support::glsl_variants({0.1});
  for (Target t : {Target::glsl330, Target::glsl450, Target::es300})
    for (Interface i : {Interface::baked, Interface::uniforms}) {
      Options o;
      o.target = t;
      o.interface = i;
      // each material alone: the library as written, without a main (the sanitizer build,
      // sanitized.hpp, generates every one but validates them alone for GLSL 330 baked only:
      // glslangValidator is not instrumented, and the linked run below validates them all)
      const bool each =
          !test_support::kSanitized || (t == Target::glsl330 && i == Interface::baked);
      for (const auto& m : mats) {
        const std::string lib = generate_library({m}, o);
        if (!each) continue;
        const ToolRun r = validate(lib, "", "bk_lib");
        ASSERT_EQ(r.rc, 0) << to_string(t) << " " << m.name << "\n" << r.out << "\n" << lib;
      }
      // all together, linked with a main
      const ToolRun linked = validate(with_main(generate_library(mats, o), mats), "-l", "bk_all");
      EXPECT_EQ(linked.rc, 0) << to_string(t) << "\n" << linked.out;
    }
}

TEST(GlslValidation, Vulkan450UniformsCompileToSpirv) {
  const std::vector<Material> mats = test_support::glsl_variants({0.2});
  Options o;
  o.target = Target::glsl450;
  o.interface = Interface::uniforms;
  const ToolRun r =
      validate(with_main(generate_library(mats, o), mats), "-V -o /dev/null", "bk_vk");
  EXPECT_EQ(r.rc, 0) << r.out;
}

TEST(GlslValidation, ReflectionShowsTheStd140Block) {
  const Material m = parse_material(
      R"({"name":"gold","model":"cook_torrance","distribution":"beckmann","alpha":0.25,
    "masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.2,0.4,1.3],"k":[3.2,2.5,1.9]},"kd":0.1})",
      "g.json");
  Options o;
  o.interface = Interface::uniforms;
  const ToolRun r = validate(with_main(generate_library({m}, o), {m}), "-l -q", "bk_reflect");
  ASSERT_EQ(r.rc, 0) << r.out;
  // kd, ks, alpha, eta, k: five vec4 at std140 offsets 0, 16, 32, 48, 64; 80 bytes in all
  EXPECT_NE(r.out.find("bk_gold_block: offset -1, type ffffffff, size 80,"), std::string::npos)
      << r.out;
  const std::pair<const char*, int> members[] = {
      {"kd", 0}, {"ks", 16}, {"alpha", 32}, {"eta", 48}, {"k", 64}};
  for (const auto& [member, offset] : members) {
    const std::string line = std::string("bk_gold_block.") + member + ": offset " +
                             std::to_string(offset) + ", type 8b52,";
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n"
                                                   << r.out;  // 8b52 = GL_FLOAT_VEC4
  }
  EXPECT_EQ(uniform_block(m).size(), 20u);
}

TEST(GlslCodegen, EmitsOnlyWhatTheMaterialUses) {
  const Material schlick =
      parse_material(R"({"name":"s","model":"cook_torrance","distribution":"beckmann","alpha":0.2,
    "masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04},"kd":0})",
                     "s.json");
  const std::string lib = generate_library({schlick}, Options{});
  for (const char* absent :
       {"bk_lambert", "0.318309886;", "bk_fresnel_dielectric", "bk_fresnel_conductor", "bk_smith",
        "bk_erfc", "bk_gaussian_d", "pow("})
    EXPECT_EQ(lib.find(absent), std::string::npos) << absent;
  EXPECT_NE(lib.find("bk_fresnel_schlick"), std::string::npos);
  EXPECT_NE(lib.find("bk_v_cavity_g"), std::string::npos);
  const Material rational =
      parse_material(R"({"name":"r","model":"cook_torrance","distribution":"beckmann","alpha":0.2,
    "masking":"smith_separable","smith_form":"rational","fresnel":{"type":"dielectric","eta":1.5},"kd":0.5})",
                     "r.json");
  const std::string lr = generate_library({rational}, Options{});
  EXPECT_EQ(lr.find("bk_erfc"), std::string::npos);  // the rational Smith needs no erf
  EXPECT_NE(lr.find("bk_beckmann_lambda_rational_a"), std::string::npos);
  EXPECT_NE(lr.find("0.318309886"), std::string::npos);  // kd != 0: the Lambert term
  EXPECT_EQ(literal(2.0), "2.0");
  EXPECT_EQ(literal(1e-30), "1.0e-30");
}

TEST(BrdfExplorer, ValidAsGlslAndAsGlslEs) {
  for (const auto& m : test_support::glsl_variants({0.3})) {
    const std::string file = generate_brdf_explorer(m);
    ASSERT_EQ(file.rfind("analytic\n", 0), 0u);
    const auto a = file.find("::begin shader\n"), b = file.find("::end shader");
    ASSERT_NE(a, std::string::npos);
    const std::string shader = file.substr(a + 15, b - a - 15);
    // BRDF Explorer turns each parameter into a uniform of the same name
    std::string uniforms;
    const auto pa = file.find("::begin parameters"), pb = file.find("::end parameters");
    ASSERT_LT(pa, pb);
    std::istringstream params(file.substr(pa, pb - pa));
    std::string line;
    while (std::getline(params, line)) {
      std::istringstream ls(line);
      std::string kind, name;
      ls >> kind >> name;
      if (kind == "float") uniforms += "uniform float " + name + ";\n";
      if (kind == "color") uniforms += "uniform vec3 " + name + ";\n";
    }
    const std::string main =
        "\nout vec4 o;\nvoid main() { o = vec4(BRDF(vec3(0.0, 0.6, 0.8), vec3(0.6, 0.0, 0.8), "
        "vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)), 1.0); }\n";
    const ToolRun es = validate(
        "#version 300 es\nprecision highp float;\n" + uniforms + shader + main, "-l", "bk_brdf_es");
    EXPECT_EQ(es.rc, 0) << m.name << "\n" << es.out;
    const ToolRun core =
        validate("#version 330 core\n" + uniforms + shader + main, "-l", "bk_brdf_330");
    EXPECT_EQ(core.rc, 0) << m.name << "\n" << core.out;
  }
}

}  // namespace
