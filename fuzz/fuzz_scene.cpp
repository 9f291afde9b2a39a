// render::load_scene: scene JSON, with environment images read by tools::read_image (as the CLI
// does) and the paths confined to the scene's folder and the data directory. Bad input must throw
// core::InputError; a scene it returns must be one the renderers can use as it is. The scene's
// folder holds env.pfm, a 4 x 2 image, so that an environment file can also be read successfully.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "brdfkit/core/error.hpp"
#include "brdfkit/render/scene.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "material_checks.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;
using fuzz::finite;
using fuzz::require;
using fuzz::unit;

void check(const Scene& s) {
  const Camera& c = s.camera;
  require(c.width >= 1 && c.width <= 8192 && c.height >= 1 && c.height <= 8192, "camera size");
  require(c.fov_y_deg >= 0.01 && c.fov_y_deg <= 179, "camera fov_y");
  require(finite(c.position) && finite(c.target) && finite(c.up), "camera vectors are finite");
  require(!s.objects.empty(), "a scene has objects");
  for (const Object& o : s.objects) {
    require(s.materials.count(o.material) == 1, "every object's material is in materials");
    require(finite(o.center), "object centres are finite");
    if (o.type == Object::Type::sphere) {
      require(std::isfinite(o.radius) && o.radius > 0, "sphere radius");
      require(o.segments_phi >= 8 && o.segments_phi <= 4096 && o.segments_theta >= 4,
              "sphere segments");
    } else if (o.type == Object::Type::plane) {
      require(unit(o.normal, 1e-9) && unit(o.tangent, 1e-9), "plane normal and tangent are unit");
      const double d =
          o.normal.x * o.tangent.x + o.normal.y * o.tangent.y + o.normal.z * o.tangent.z;
      require(std::abs(d) <= 1e-9, "a plane's tangent is orthogonal to its normal");
      require(o.size[0] > 0 && o.size[0] <= 1e6 && o.size[1] > 0 && o.size[1] <= 1e6, "plane size");
    } else {
      require(!o.file.empty() && finite(o.translate), "mesh file and translation");
      require(std::isfinite(o.scale) && o.scale > 0, "mesh scale");
    }
  }
  require(s.lights.size() <= kMaxLights, "at most kMaxLights lights");
  require(!s.lights.empty() || s.environment.has_value(), "lights or an environment");
  for (const Light& l : s.lights) {
    require(finite(l.intensity) && l.intensity.x >= 0 && l.intensity.y >= 0 && l.intensity.z >= 0,
            "light intensities are finite and >= 0");
    require(finite(l.position), "light positions are finite");
    if (l.type == Light::Type::directional) require(unit(l.direction, 1e-9), "light direction");
  }
  if (s.environment) {
    const Image& e = s.environment->radiance;
    require(e.width >= 2 && e.height >= 2 && e.width <= 16384 && e.height <= 16384 &&
                e.channels == 3 &&
                e.data.size() == static_cast<std::size_t>(e.width) * e.height * 3,
            "environment image size");
    require(std::isfinite(s.environment->scale) && s.environment->scale >= 0, "environment scale");
  }
  require(s.shadow.pcf % 2 == 1, "the shadow filter is odd");
  for (const auto& [name, m] : s.materials) fuzz::check_material(m, s.source.string());
  Vec3<double> centre;
  double radius = 0;
  s.bounds(centre, radius);
  require(finite(centre) && std::isfinite(radius) && radius > 0, "Scene::bounds");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool env = [] {
    std::string pfm = "PF\n4 2\n-1.0\n";
    const float rgb[3] = {0.25f, 0.5f, 1.0f};
    for (int i = 0; i < 8; ++i) pfm.append(reinterpret_cast<const char*>(rgb), sizeof rgb);
    fuzz::write_input("env.pfm", reinterpret_cast<const std::uint8_t*>(pfm.data()), pfm.size());
    return true;
  }();
  (void)env;
  const auto file = fuzz::write_input("scene.json", data, size);
  try {
    check(load_scene(file, tools::read_image, PathPolicy::confined));
  } catch (const core::InputError&) {
  }
  return 0;
}
