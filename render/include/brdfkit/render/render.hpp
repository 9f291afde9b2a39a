// The two renderers of a scene, and what they produce: a linear radiance image and a G-buffer
// (per pixel the world position, the object, the shading frame and the material), so the
// pairs (wi, wo) a scene produces can be recovered from its image.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "brdfkit/render/scene.hpp"
#include "brdfkit/render/shading.hpp"

namespace brdfkit::render {

struct RenderBuffers {
  Image color;       ///< 3 channels, linear radiance
  Image position;    ///< xyz, w = object index + 1 (0: background)
  Image normal;      ///< shading normal xyz, w = material index (into ShadingTables::materials)
  Image tangent;     ///< shading tangent xyz (orthogonal to the normal)
  Image visibility;  ///< reference only: 1 channel, bit l set when light l is visible
  /// raster only, per light: the extent of its shadow map (world units for a directional light,
  /// per unit distance for a point light; / resolution per texel), 0 without one
  std::vector<double> shadow_texel;
  /// raster only, per light: the shadow map's view-projection, as the shader gets it (float)
  std::vector<glm::dmat4> shadow_view_projection;
  double frame_ms = 0;   ///< raster: median time of a frame (shadow passes + main pass)
  double shadow_ms = 0;  ///< raster: of which the shadow passes
};

/// The CPU reference: one ray per pixel centre, exact spheres and rectangles (OBJ meshes as
/// triangles with interpolated normals), exact hard shadows by shadow rays, and the C++ BRDF in
/// double. Threads over rows.
RenderBuffers render_reference(const Scene& s, const ShadingTables& t);

/// Per point (on object objects[i], -1 for none): is light `light` visible from it, by an exact
/// shadow ray against the scene's spheres, planes and meshes? A sphere or plane is left out of
/// its own points' rays (convex: it cannot occlude a point of itself that faces the light).
std::vector<unsigned char> light_visible(const Scene& s, std::size_t light,
                                         const std::vector<Vec3<double>>& points,
                                         const std::vector<int>& objects);
/// For each target point q: the light-space depth (point light: the distance from the light;
/// directional: the coordinate along the beam) of the first surface of the exact scene that the
/// light's ray through q meets, as a shadow map stores it; infinity where it meets nothing.
/// cos_hit, when given: |cos| between that ray and the surface's normal there (1 for no hit).
/// grazing, when given: 1 where that surface is a sphere and the ray passes it nearer its rim
/// than its tessellation's facets reach (the raster's sphere may miss the ray).
std::vector<double> first_surface_depth(const Scene& s, std::size_t light,
                                        const std::vector<Vec3<double>>& targets,
                                        std::vector<double>* cos_hit = nullptr,
                                        std::vector<unsigned char>* grazing = nullptr);

/// The camera's ray through pixel (x, y) (row 0 at the top), as the rasterizer projects it.
void camera_ray(const Camera& c, double x, double y, Vec3<double>& origin, Vec3<double>& dir);

/// Radiance at a shading point with every light visible (as the G-buffer analysis uses it),
/// or with the visibility bits given.
Rgb<double> shade(const Scene& s, const ShadingTables& t, int material, const Material& m,
                  const Frame& f, const Vec3<double>& p, const Vec3<double>& wo,
                  unsigned visible = ~0u);

}  // namespace brdfkit::render

namespace brdfkit::render {

struct SceneShader;

struct RasterOptions {
  int frames = 1;  ///< frames drawn; frame_ms is their median (the first includes llvmpipe's JIT)
};

/// Rasterizes the scene with the given shaders on the current GL 4.5 context (see
/// gl::GlContext): one shadow pass per shadow map, a background pass, then the objects into
/// four RGBA32F targets (colour and the G-buffer). Throws std::runtime_error for GL errors and
/// std::invalid_argument for scenes it cannot shadow (a point light that sees the scene over
/// more than 160 degrees would need a cube map).
RenderBuffers render_raster(const Scene& s, const ShadingTables& t, const SceneShader& shader,
                            const RasterOptions& o = {});

}  // namespace brdfkit::render
