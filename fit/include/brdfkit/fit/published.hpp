// Published fits as brdfkit materials.
//
// Ngan, Durand & Matusik 2005, "Experimental Analysis of BRDF Models", Cook-Torrance fits to
// MERL, in bsdfbenchmark/bbm's .fit text format (data/published_fits/, BSD-3-style):
//   name = Aggregate(Lambertian(albedo = [r, g, b]), NganCookTorrance(albedo = [r, g, b],
//          eta = F0, roughness = m))
// Their model (fitting.md §3.1): f = rho_d / pi + ks D G F / (pi cos_i cos_o), normalised
// Beckmann D with RMS slope m, the V-cavity G, Schlick F with F0 stored in the field "eta".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "brdfkit/brdf/material.hpp"

namespace brdfkit::fit {

/// The names in a Ngan Cook-Torrance .fit file. Throws core::InputError.
std::vector<std::string> ngan_names(const std::filesystem::path& file);

/// One material. as_published = true keeps Ngan's convention (denominator pi); false converts
/// to brdfkit's (denominator 4, ks x 4/pi), which leaves f unchanged. Throws core::InputError.
Material import_ngan_cook_torrance(const std::filesystem::path& file, const std::string& name,
                                   bool as_published);

}  // namespace brdfkit::fit
