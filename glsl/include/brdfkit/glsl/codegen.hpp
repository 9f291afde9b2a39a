// GLSL export. Every generated function is the twin of a C++ term with the same name and the
// same numerically stable form (brdfkit::beckmann_d <-> bk_beckmann_d, tan^2 from |n x h|^2,
// (1 - c)^5 by multiplication, cos_d from |wi + wo| / 2). GLSL has no erf: the exact Smith
// Lambda is the C++ float form, exp(-a^2) times a rational function of a (within 4.2e-9 of the
// exact one; brdfkit::beckmann_lambda_exact_ratio_a). Only what a material uses is emitted.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "brdfkit/brdf/material.hpp"

namespace brdfkit::glsl {

enum class Target { glsl330, glsl450, es300 };
enum class Interface {
  baked,     ///< the material's numbers are literals in the code
  uniforms,  ///< the numbers live in a std140 uniform block per material (valid for Vulkan at 450)
};
std::string to_string(Target t);
Target target_from_string(
    const std::string& s);  ///< "330", "450", "es300"; throws std::invalid_argument
Interface interface_from_string(const std::string& s);

struct Options {
  Target target = Target::glsl330;
  Interface interface = Interface::baked;
  bool version_line =
      true;               ///< start with #version (and ES precision); off to splice into a shader
  int first_binding = 0;  ///< uniform-block binding of the first material (450 only)
};

/// The GLSL identifier of a material: "bk_" + its name with every other character an '_'.
std::string entry_point(const Material& m);

/// The functions a material needs, by their GLSL names (for tests and reports).
std::set<std::string> used_functions(const MaterialParams<double>& p);

/// A self-contained library: the used term functions once, then per material
/// `vec3 bk_<name>(vec3 wi, vec3 wo)` (local frame, z = normal) and
/// `vec3 bk_<name>_world(vec3 L, vec3 V, vec3 N, vec3 T, vec3 B)`. No main(). A material with
/// several specular lobes gets each further lobe as `bk_<name>_lobe2`, ... (no diffuse term),
/// which bk_<name> adds to its first lobe and kd.
std::string generate_library(const std::vector<Material>& materials, const Options& o);

/// The std140 contents of a material's uniform block (Interface::uniforms), in the order the
/// block declares them: one vec4 per parameter group (kd; ks, alpha, the Fresnel parameters of
/// each lobe, a further lobe's named with _2, _3, ...).
std::vector<float> uniform_block(const Material& m);
std::string uniform_block_name(const Material& m);

/// Disney BRDF Explorer's .brdf format: a parameters block and `vec3 BRDF(vec3 L, vec3 V,
/// vec3 N, vec3 X, vec3 Y)`; the GLSL is valid as 330 core, 410 (the Explorer's templates) and
/// 300 es. Numbers are written with 9 significant digits (they round-trip a float); alpha is a
/// slider over [kMinAlpha, kMaxAlpha], and the Gaussian's k is computed from it in the shader.
std::string generate_brdf_explorer(const Material& m);

/// Text safe inside a // comment: control characters (a newline would end it) become spaces.
std::string comment_text(const std::string& s);

/// A GLSL float literal that round-trips a float: always with a '.' or an exponent.
std::string literal(double v);

}  // namespace brdfkit::glsl
