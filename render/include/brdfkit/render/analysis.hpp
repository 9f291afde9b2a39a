// Comparing a raster image with the reference, reading BRDF samples and (wi, wo) pairs back
// from a G-buffer, and pruning a scene's shader within an accuracy budget.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "brdfkit/measured/table.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"

namespace brdfkit::render {

/// Image error of `test` against `reference`. Pixel error: max over channels of |a - b|, over
/// (max over channels of b + floor), floor = 1e-3 x the reference's 99th-percentile value.
/// Silhouette pixels: coverage or object differs within a 3 x 3 neighbourhood (in either image).
/// Shadow-edge pixels: the reference's visibility bits differ within `shadow_edge_radius`.
struct ImageError {
  std::size_t pixels = 0, covered = 0;
  std::size_t coverage_mismatch = 0;  ///< covered in one image only
  std::size_t silhouette = 0, shadow_edge = 0;
  // interior: covered in both, neither silhouette nor shadow edge
  std::size_t interior = 0;
  double rel_rms = 0;  ///< sqrt(sum |a - b|^2 / sum b^2) over interior pixels, all channels
  double p50 = 0, p95 = 0, p99 = 0, max = 0;  ///< of the pixel error, interior
  /// Over all pixels except silhouettes: includes shadow-edge pixels, so it measures the shadow
  /// map.
  double rel_rms_with_shadow_edges = 0;
  double rel_rms_all = 0;  ///< every pixel
  std::string summary() const;
};
ImageError compare_images(const RenderBuffers& test, const RenderBuffers& reference,
                          int shadow_edge_radius = 2);
/// ImageError's pixel error at every pixel (row-major, row 0 first); NaN where neither image
/// covers the pixel. `render --compare` draws it.
std::vector<double> pixel_errors(const RenderBuffers& test, const RenderBuffers& reference);

/// The raster image checked pixel by pixel against the C++ shading at the raster's own geometry
/// (its G-buffer's position, normal and tangent: the tessellation's facets are not an error),
/// each pixel within a tolerance derived from its own causes (render::check_pixels).
struct PixelCheck {
  std::size_t pixels = 0;       ///< covered raster pixels, every one checked
  std::size_t shadow_edge = 0;  ///< of which a light's exact visibility changes within the
                                ///< reach of its shadow map's filter (they may be lit 0 ... 1)
  std::size_t over = 0;         ///< pixels whose error exceeds their tolerance
  double worst = 0;             ///< max over pixels and channels of |raster - C++| / tolerance
  double tessellation = 0;      ///< max relative |C++ at the raster's geometry - the reference|
  std::string where;            ///< the worst pixel
  bool passed() const { return over == 0; }
  std::string summary() const;
};
/// Per pixel and channel, C++ = sum over lights V_l f(wi_l, wo) cos_i E_l + the environment term,
/// at the raster pixel's point, frame and wo, V_l from an exact shadow ray (0 or 1), and
///   tolerance = R u (sum_l L_l + env)                       the shader's float chain, R u = 2^-17
///             + sum_l sum_j max_s |L_l(x + s 16 2^-24 e_j) - L_l(x)|   the float directions (the
///                six local components of wi and wo, each a float dot product with a unit vector)
///             + 2^-7 s_env (A_spec spread(env) + kd spread(irradiance))  GL's bilinear weights
///                (8 bits, truncated, per axis; spread: the range of the texels around the lookup)
///             + L_l for each shadowing light whose map may answer otherwise than the exact ray
///                anywhere in the PCF's reach: r + 1/2 texels about the point (r the PCF radius;
///                texel = extent / res, x the depth along the map's axis for a point light), each
///                texel's stored depth (the first surface the light's ray through it meets) set
///                against d_p - bias with the bias at theta_i -+ half a tessellation step, +- half
///                the constant bias and the facets' depth error where the tap's ray meets a sphere
///             + 2 FLT_MIN E_l / (pi alpha^2 cos^4 theta_h cos_o)  where D underflows in float.
/// The tessellation (facets, interpolated normals) is no part of the tolerance: the C++ side is
/// shaded at the facets' own points; `tessellation` reports how far that is from the reference
/// on the exact surface. `emitted`: the materials the shader was generated from, when they
/// differ from the scene's (a pruned shader); by default the scene's.
PixelCheck check_pixels(const Scene& s, const ShadingTables& t, const RenderBuffers& raster,
                        const RenderBuffers* reference = nullptr,
                        const std::map<std::string, Material>& emitted = {});

/// One (wi, wo) pair per light per covered pixel, in the local frame the G-buffer records.
struct ScenePair {
  int material = 0;  ///< index into ShadingTables::materials
  int light = 0;
  Vec3<double> wi, wo;
  Rgb<double> e;  ///< the light's E at the point
};

/// The shading points of a G-buffer (every covered pixel, or every `stride`-th).
struct ShadingPoint {
  int material = 0;
  int x = 0, y = 0;  ///< the pixel
  int object = -1;   ///< index into Scene::objects
  Frame frame;
  Vec3<double> p, wo;
};
std::vector<ShadingPoint> shading_points(const Scene& s, const RenderBuffers& gbuffer,
                                         int stride = 1);

/// What image_samples did with the pixels of its material.
struct SampleRejections {
  std::size_t pixels = 0;     ///< covered pixels of the material
  std::size_t recorded = 0;   ///< samples recorded
  std::size_t shadowed = 0;   ///< the light occluded at the point (exact shadow ray)
  std::size_t grazing_i = 0;  ///< cos theta_i < min_cos (the light at or below the horizon)
  std::size_t grazing_o = 0;  ///< cos theta_o < min_cos
  double min_cos = 0;
  std::string summary() const;  ///< one line, as the CSV header carries it
};

/// BRDF samples from an image of a scene with one light and no environment (the sphere method):
/// per covered pixel of material `material`, f = L / (E cos theta_i) at the G-buffer's (wi, wo).
/// A sample is recorded only where all of that is known: the light's direction and E at the
/// pixel's point (light_at), cos theta_i and cos theta_o at least min_cos, and the light visible
/// from the point by an exact shadow ray (light_visible). The image must have been rendered with
/// the light's shadows off (Light::shadows false), so that a visible pixel carries no shadow-map
/// error; an occluded pixel is left out, never recorded as f = 0. `why` receives the counts.
/// Throws std::invalid_argument when the scene has other lights, an environment or a shadowing
/// light.
measured::Table image_samples(const Scene& s, const RenderBuffers& image, int material,
                              double min_cos = 0.05, SampleRejections* why = nullptr);

/// The sphere method over `positions` light positions: the scene's one light is swept so that
/// the angle between light and camera, seen from object 0 (a sphere's centre, otherwise the
/// camera target), runs 10 .. 150 degrees, rising over the object (rotating view toward the
/// camera's up); a point light keeps its distance. With one position the light stays as given.
/// Each image comes from render_raster with the light's shadows off (a GL context must be
/// current) and is read by image_samples(material), which leaves out the occluded pixels; the
/// tables are concatenated, and the description ends with the rejection counts of them all.
/// `brdfkit render --samples-out --sweep N`, its tests and the glsl_scenes notebook all measure
/// through this function. Throws std::invalid_argument for a scene with other lights or an
/// environment, or positions < 1.
/// on_step, where given, is called before each light position with its label ("light 80 deg
/// from the camera", the angle rounded down): `brdfkit render --sweep`'s progress line.
measured::Table sphere_samples(Scene s, int positions, int material = 0,
                               SampleRejections* why = nullptr,
                               const std::function<void(const std::string&)>& on_step = {});

/// One step of pruning and its measured error.
struct PruneStep {
  std::string material;
  std::string change;  ///< e.g. "exact dielectric Fresnel -> Schlick (f0 from eta)"
  double error = 0;  ///< max pixel error / the material's peak radiance, over the G-buffer's points
  double rms = 0;    ///< RMS of the same, relative to the RMS radiance
  bool accepted = false;
};
struct PruneResult {
  std::map<std::string, Material> materials;  ///< per used material key: what to emit
  std::vector<PruneStep> steps;
  std::size_t points = 0;  ///< shading points the errors were measured on
};

/// Tries, per used material and in this order: exact Fresnel -> Schlick, exact Smith Lambda ->
/// Walter's rational, dropping the diffuse term, dropping the specular term. Each is measured
/// cumulatively on the scene's shading points (all lights visible, environment included) against
/// the material as given, and kept only if the error stays within max_error.
/// on_material, where given, is called before each material with its key: `brdfkit glsl
/// --max-error`'s progress line.
PruneResult prune(const Scene& s, const ShadingTables& t, const RenderBuffers& gbuffer,
                  double max_error,
                  const std::function<void(const std::string&)>& on_material = {});

}  // namespace brdfkit::render
