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

/// Loew, Kronander, Ynnerman & Unger 2012, "BRDF Models for Accurate and Efficient Rendering of
/// Glossy Surfaces", Cook-Torrance fits to MERL (bbm's low_cooktorrance_E2.fit):
///   name = Aggregate(Lambertian(albedo = [r, g, b]), LowCookTorrance(albedo = [r, g, b],
///          roughness = m, eta = n))
/// Their model (bbm's cooktorrance.h, fitting.md section 3.2): f = rho_d / pi + ks D' G F /
/// (pi cos_i cos_o), D' the Beckmann distribution without its 1/pi, the V-cavity G, the exact
/// dielectric Fresnel with index n. As a brdfkit material: denominator 4 and ks x 4 (pi D' /
/// pi = 4 D / 4 with D normalised), which leaves f unchanged.
std::vector<std::string> low_names(const std::filesystem::path& file);
/// Whether the file's first material line is a LowCookTorrance one (else it is read as Ngan's).
bool is_low_cook_torrance_file(const std::filesystem::path& file);
Material import_low_cook_torrance(const std::filesystem::path& file, const std::string& name);

}  // namespace brdfkit::fit
