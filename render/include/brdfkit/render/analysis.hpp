// Comparing a raster image with the reference, reading BRDF samples and (wi, wo) pairs back
// from a G-buffer, and pruning a scene's shader within an accuracy budget.
#pragma once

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
  Frame frame;
  Vec3<double> p, wo;
};
std::vector<ShadingPoint> shading_points(const Scene& s, const RenderBuffers& gbuffer,
                                         int stride = 1);

/// BRDF samples from an image of a scene with one light and no environment (the sphere method):
/// per covered pixel of material `material`, f = L / (E cos theta_i) at the G-buffer's (wi, wo).
/// Pixels with cos theta_i or cos theta_o below min_cos are left out. Throws
/// std::invalid_argument when the scene has other lights or an environment.
measured::Table image_samples(const Scene& s, const RenderBuffers& image, int material,
                              double min_cos = 0.05);

/// The sphere method over `positions` light positions: the scene's one light is swept so that
/// the angle between light and camera, seen from object 0 (a sphere's centre, otherwise the
/// camera target), runs 10 .. 150 degrees, rotating about view x up; a point light keeps its
/// distance. With one position the light stays as given. Each image comes from render_raster
/// (a GL context must be current) and is read by image_samples(material); the tables are
/// concatenated. `brdfkit render --samples-out --sweep N`, its tests and the glsl_scenes notebook
/// all measure through this function. Throws std::invalid_argument for a scene with other
/// lights or an environment, or positions < 1.
measured::Table sphere_samples(Scene s, int positions, int material = 0);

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
PruneResult prune(const Scene& s, const ShadingTables& t, const RenderBuffers& gbuffer,
                  double max_error);

}  // namespace brdfkit::render
