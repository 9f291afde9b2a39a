// What a pixel's radiance is, defined once for the raster and reference renderers:
//
//   L(p, wo) = sum over lights  V_l f(wi_l, wo) cos(theta_i) E_l
//            + s_env [ env(r) A_spec(cos theta_o) + kd Irr(n) ]      (when the scene has an
//            environment)
//
// E_l = I / d^2 for a point light, the irradiance for a directional one; V_l the visibility
// (exact on the reference, shadow-mapped on the raster). The environment term is the course
// notes' reflection mapping made energy-consistent: the mirror direction r = 2 (n.wo) n - wo
// looks up the lat-long map, weighted by the specular lobe's directional albedo A_spec (the
// material with kd = 0, by quadrature, averaged over azimuth), plus the diffuse part kd times
// the cosine-weighted irradiance Irr(n) / pi, precomputed from the map. Reflection mapping
// ignores occlusion; neither renderer shadows the environment.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/render/scene.hpp"

namespace brdfkit::render {

inline constexpr int kAlbedoTableSize = 64;  ///< A_spec at cos theta_o = i / 63

/// A_spec(cos theta_o) at kAlbedoTableSize points (rgb each); zeros for a Lambert material.
std::vector<Rgb<double>> specular_albedo_table(const Material& m);
/// Linear interpolation in the table, as the shader does it.
Rgb<double> lookup_albedo(const std::vector<Rgb<double>>& table, double cos_o);

/// Irr(n) / pi for every texel direction of a w x h lat-long map: (1/pi) sum L(w) max(0, n.w) dw
/// over the environment's texels.
Image irradiance_map(const Image& env, int w = 64, int h = 32);

/// Direction <-> lat-long texture coordinates (see Environment).
Vec2<double> latlong_uv(const Vec3<double>& d);
/// Bilinear lookup at uv with the GL sampler's rules (texel centres at (i + 0.5) / w, repeat in
/// u, clamp to edge in v).
Rgb<double> sample_bilinear(const Image& img, const Vec2<double>& uv);

/// Everything the shading needs per scene, computed once and shared by both renderers.
struct ShadingTables {
  std::vector<std::string> materials;            ///< used materials, in shader order
  std::vector<std::vector<Rgb<double>>> albedo;  ///< per material (empty without environment)
  std::vector<std::string> albedo_of;            ///< the material JSON each albedo row belongs to
  Image irradiance;                              ///< empty without environment
};
/// overrides: per material key, the material a pruned shader emits instead (its albedo rows
/// must be the pruned material's, or the environment term would not match the shader's BRDF).
ShadingTables shading_tables(const Scene& s, const std::map<std::string, Material>& overrides = {});
/// The material JSON text that ShadingTables::albedo_of records.
std::string material_fingerprint(const Material& m);

/// The world-space local frame of a shading point: n, and t made orthogonal to n; b = n x t.
struct Frame {
  Vec3<double> n, t, b;
  Vec3<double> to_local(const Vec3<double>& w) const {
    return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)};
  }
};
Frame make_frame(const Vec3<double>& n, const Vec3<double>& t);

/// Direction to light l from p, and its E_l (no visibility).
void light_at(const Light& l, const Vec3<double>& p, Vec3<double>& wi, Rgb<double>& e);

/// The environment term at a point (0 without an environment).
Rgb<double> environment_term(const Scene& s, const ShadingTables& t, int material,
                             const Material& m, const Frame& f, const Vec3<double>& wo);

}  // namespace brdfkit::render
