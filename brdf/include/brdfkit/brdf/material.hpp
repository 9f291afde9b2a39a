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

struct Material {
  std::string name;
  MaterialParams<double> params;
  std::string description;
  nlohmann::json fit;  ///< the "fit" block of a fitted material (null otherwise), kept verbatim
};

/// Smallest and largest alpha brdfkit accepts (kAlphaParam, model.hpp).
inline constexpr double kMinAlpha = kAlphaParam.valid.lo;
inline constexpr double kMaxAlpha = kAlphaParam.valid.hi;

/// Throws std::invalid_argument naming the first bad parameter (alpha outside
/// [kMinAlpha, kMaxAlpha], eta <= 0, k < 0, f0 outside [0, 1], negative albedo, any NaN/Inf,
/// an anisotropic Gaussian): every range is its ParamSpec's (model.hpp). Never clamped.
void validate(const MaterialParams<double>& p);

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

}  // namespace brdfkit
