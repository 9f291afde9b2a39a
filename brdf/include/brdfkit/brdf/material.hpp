// An analytic material: its parameters plus a name, read from and written to brdfkit's
// material JSON (the format is documented in README.md, "Material JSON").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit {

struct Material {
  std::string name;
  MaterialParams<double> params;
  std::string description;
  nlohmann::json fit;  ///< the "fit" block of a fitted material (null otherwise), kept verbatim
};

/// Smallest and largest alpha brdfkit accepts. Below 1e-4 the lobe is narrower than the
/// angular resolution of a float direction near the normal; above 100 every term is flat.
inline constexpr double kMinAlpha = 1e-4;
inline constexpr double kMaxAlpha = 100.0;

/// Throws std::invalid_argument naming the first bad parameter (alpha outside
/// [kMinAlpha, kMaxAlpha], eta <= 0, k < 0, f0 outside [0, 1], negative albedo, any NaN/Inf,
/// an anisotropic Gaussian). Values are never clamped.
void validate(const MaterialParams<double>& p);

/// Parses material JSON. `source` names the file in errors. Throws core::InputError naming the key.
Material material_from_json(const nlohmann::json& j, const std::string& source);
Material parse_material(std::string_view text, const std::string& source);
Material load_material(const std::filesystem::path& file);

/// The canonical JSON of a material: every key explicit, readable by material_from_json.
nlohmann::json material_to_json(const Material& m);

/// Names for the enums, as spelled in the JSON.
std::string to_string(Model v);
std::string to_string(Distribution v);
std::string to_string(Masking v);
std::string to_string(SmithForm v);
std::string to_string(FresnelType v);
std::string to_string(SchlickCosine v);
std::string to_string(Denominator v);

/// One line describing the model's structure, e.g. "cook_torrance beckmann smith_correlated
/// exact, dielectric Fresnel, 4 denominator".
std::string describe(const MaterialParams<double>& p);

}  // namespace brdfkit
