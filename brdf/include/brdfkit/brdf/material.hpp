// An analytic material: its parameters plus a name, read from and written to brdfkit's
// material JSON (the format is documented in README.md, "Material JSON").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit {

/// The most specular lobes a material has.
inline constexpr std::size_t kMaxLobes = 4;

/// An analytic material: one diffuse term and one or more specular lobes,
///   f = kd / pi + sum over lobes l of ks_l D_l G_l F_l / (c_l cos_i cos_o).
/// `params` holds the diffuse term and the first lobe (a one-lobe material is `params` alone);
/// `lobes` the further lobes, each a cook_torrance MaterialParams with kd = 0 and its own
/// distribution, alpha, masking, Fresnel, ks and denominator.
struct Material {
  std::string name;
  MaterialParams<double> params;
  std::string description;
  nlohmann::json fit;  ///< the "fit" block of a fitted material (null otherwise), kept verbatim
  std::vector<MaterialParams<double>> lobes;
};

/// Smallest and largest alpha brdfkit accepts (kAlphaParam, model.hpp).
inline constexpr double kMinAlpha = kAlphaParam.valid.lo;
inline constexpr double kMaxAlpha = kAlphaParam.valid.hi;

/// Throws std::invalid_argument naming the first bad parameter (alpha outside
/// [kMinAlpha, kMaxAlpha], eta <= 0, k < 0, f0 outside [0, 1], negative albedo, any NaN/Inf,
/// an anisotropic Gaussian): every range is its ParamSpec's (model.hpp). Never clamped.
void validate(const MaterialParams<double>& p);
/// validate() of every lobe, and a multi-lobe material's structure: a cook_torrance, at most
/// kMaxLobes lobes, the further lobes cook_torrance with kd = 0.
void validate(const Material& m);

/// Every lobe's parameters, the first (with kd) first.
std::vector<MaterialParams<double>> lobes_of(const Material& m);

/// f(wi, wo) of the whole material: the sum over its lobes (cosine excluded).
inline Rgb<double> eval_material(const Material& m, const Vec3<double>& wi,
                                 const Vec3<double>& wo) {
  Rgb<double> f = eval_material(m.params, wi, wo);
  for (const MaterialParams<double>& l : m.lobes) f += eval_material(l, wi, wo);
  return f;
}

/// Parses material JSON. `source` names the file in errors. Throws core::InputError naming the key.
Material material_from_json(const nlohmann::json& j, const std::string& source);
Material parse_material(std::string_view text, const std::string& source);
Material load_material(const std::filesystem::path& file);

/// The canonical JSON of a material: every key explicit, readable by material_from_json.
nlohmann::json material_to_json(const Material& m);

/// The parameters the material's terms read (kd, ks, alpha, and its Fresnel's), each once.
std::vector<const ParamSpec*> active_params(const MaterialParams<double>& p);

/// One line describing the model's structure, e.g. "cook_torrance beckmann smith_correlated
/// exact, dielectric Fresnel, 4 denominator".
std::string describe(const MaterialParams<double>& p);
/// describe() of every lobe, joined by "; lobe N: ".
std::string describe(const Material& m);

}  // namespace brdfkit
