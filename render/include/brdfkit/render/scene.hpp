// A scene for `brdfkit render`: a camera, objects with materials, point and directional lights,
// an optional lat-long environment, and shadow-map options. Read from JSON (format in README.md,
// "Scene JSON") or built in by name. World space is right-handed with +y up.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/render/image.hpp"

namespace brdfkit::render {

struct Camera {
  Vec3<double> position{0, 1, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fov_y_deg = 40;
  int width = 256, height = 256;
};

struct Object {
  enum class Type { sphere, plane, mesh } type = Type::sphere;
  std::string material;  ///< key into Scene::materials
  // sphere
  Vec3<double> center{0, 0, 0};
  double radius = 1;
  int segments_phi = 96, segments_theta = 48;  ///< raster tessellation (the reference is exact)
  // plane: a rectangle through `center` with normal `normal`, extent size[0] along `tangent`
  Vec3<double> normal{0, 1, 0}, tangent{1, 0, 0};
  double size[2] = {10, 10};
  // mesh (OBJ): positions are scale * p + translate
  std::filesystem::path file;
  Vec3<double> translate{0, 0, 0};
  double scale = 1;
};

inline constexpr std::size_t kMaxLights =
    12;  ///< each shadowing light takes one of the 16 texture units

struct Light {
  enum class Type { point, directional } type = Type::point;
  Vec3<double> position{0, 5, 0};    ///< point
  Vec3<double> direction{0, -1, 0};  ///< directional: the direction the light travels
  Rgb<double> intensity{10};         ///< point: W/sr; directional: irradiance normal to the beam
  bool shadows = true;
};

struct ShadowOptions {
  int resolution = 1024;  ///< shadow-map texels per side
  int pcf = 3;            ///< percentage-closer filter: pcf x pcf texels (odd; 1 = none)
  double bias = 1;  ///< constant depth bias, in shadow-map texels (world size at the receiver)
  double slope_bias = 1;  ///< bias per texel of PCF reach per unit tan(theta_i) (tan capped at 20)
};

/// A lat-long (equirectangular) radiance image: u = 0.5 + atan2(d.x, -d.z) / 2 pi, v = acos(d.y) /
/// pi, row 0 at the top (+y). Bilinear, wrapping in u and clamped in v, on both renderers.
struct Environment {
  Image radiance;  ///< 3 channels
  double scale = 1;
  std::string source;  ///< file name or "procedural:sky"
};

struct Scene {
  std::string name;
  Camera camera;
  std::map<std::string, Material> materials;
  std::vector<Object> objects;
  std::vector<Light> lights;
  std::optional<Environment> environment;
  ShadowOptions shadow;
  Rgb<double> background{0};  ///< where no object is hit and there is no environment
  std::filesystem::path source;

  /// The materials objects use, in order of first use (unused ones are left out everywhere).
  std::vector<std::string> used_materials() const;
  /// Bounding sphere of all objects.
  void bounds(Vec3<double>& center, double& radius) const;
};

/// Reads an image (EXR, HDR, PNG, ...) as linear float RGB; throws core::InputError naming the
/// file.
using ImageLoader = std::function<Image(const std::filesystem::path&)>;

/// Where the files a scene names may be: `confined`, inside the scene file's folder or brdfkit's
/// data directory (after following links and ".."); `anywhere` the user can read.
enum class PathPolicy { confined, anywhere };

/// Parses scene JSON; material, mesh and environment paths are relative to the scene file's
/// directory, then to brdfkit's data directory (so "materials/gold_beckmann_smith.json" always
/// resolves). Throws core::InputError naming the file and the key, also for a path outside those
/// two folders unless `paths` is PathPolicy::anywhere.
Scene parse_scene(const nlohmann::json& j, const std::filesystem::path& source,
                  const ImageLoader& load_image, PathPolicy paths = PathPolicy::confined);
Scene load_scene(const std::filesystem::path& file, const ImageLoader& load_image,
                 PathPolicy paths = PathPolicy::confined);

/// Built-in scenes: "sphere_point" (sphere under a point light, shadow on a plane),
/// "sphere_env" (the same under the procedural sky environment), "material_grid".
std::vector<std::string> builtin_scene_names();
std::string builtin_scene_description(const std::string& name);
Scene builtin_scene(const std::string& name);  ///< throws std::invalid_argument

/// The procedural sky used by built-in scenes: a gradient with a warm sun disc, width x width/2.
Image procedural_sky(int width);

/// Replaces every object's material (`--material`).
void replace_materials(Scene& s, const Material& m);

}  // namespace brdfkit::render
