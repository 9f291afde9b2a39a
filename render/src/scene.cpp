#include "brdfkit/render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/json_reader.hpp"
#include "brdfkit/measured/color.hpp"

namespace brdfkit::render {
namespace {

using json = nlohmann::json;
using core::Reader;

constexpr double kBig = 1e6;

bool inside(const std::filesystem::path& p, const std::filesystem::path& dir) {
  std::error_code ec;
  // absolute first: weakly_canonical leaves a relative path whose first part does not exist as it
  // is
  const auto a = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  if (ec) return false;
  const auto d =
      std::filesystem::weakly_canonical(std::filesystem::absolute(dir.empty() ? "." : dir, ec), ec);
  if (ec) return false;
  auto ai = a.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++ai) {
    if (di->empty()) continue;  // a trailing separator
    if (ai == a.end() || *ai != *di) return false;
  }
  return true;
}

// `where` is the key naming the path, for the error.
std::filesystem::path resolve(const std::filesystem::path& p,
                              const std::filesystem::path& scene_file, PathPolicy policy,
                              const std::string& where) {
  std::error_code ec;
  std::filesystem::path found =
      scene_file.parent_path() / p;  // the error names it relative to the scene
  if (p.is_absolute()) {
    found = p;
  } else if (!std::filesystem::exists(found, ec)) {
    const auto data = measured::data_dir() / p;
    if (std::filesystem::exists(data, ec)) found = data;
  }
  if (policy == PathPolicy::confined && !inside(found, scene_file.parent_path()) &&
      !inside(found, measured::data_dir()))
    throw core::InputError(scene_file.string(), "key \"" + where + "\"",
                           "the path " + core::excerpt(p.string(), 80) +
                               " is outside the scene's folder and the data directory "
                               "(--allow-paths-outside allows it)");
  // a scene that names a file that is not there is a bad scene for every command, also for one
  // that never opens the file (`glsl --scene` does not read a mesh)
  if (!std::filesystem::exists(found, ec))
    throw core::InputError(
        scene_file.string(), "key \"" + where + "\"",
        (ec ? "cannot reach " + core::excerpt(found.string(), 120) + ": " + ec.message()
            : "no such file: " + core::excerpt(found.string(), 120)));
  return found;
}

Camera read_camera(Reader r) {
  Camera c;
  if (r.has("position")) c.position = r.vec3("position");
  if (r.has("target")) c.target = r.vec3("target");
  if (r.has("up")) c.up = r.vec3("up", true);
  if (r.has("fov_y")) c.fov_y_deg = r.number("fov_y", 0.01, 179, false, "in [0.01, 179] degrees");
  if (r.has("width")) c.width = r.integer("width", 1, 8192);
  if (r.has("height")) c.height = r.integer("height", 1, 8192);
  r.reject_unknown();
  const Vec3<double> f = c.target - c.position;
  if (!(glm::length(f) >= 1e-6)) r.fail("target", "the camera's target equals its position");
  if (glm::length(glm::cross(f, c.up)) <= 1e-9 * glm::length(f) * glm::length(c.up))
    r.fail("up", "the camera's up vector is parallel to its view direction");
  return c;
}

Object read_object(Reader r, const std::filesystem::path& scene_file,
                   const std::set<std::string>& materials, PathPolicy paths) {
  Object o;
  const std::string type = r.string("type", {"sphere", "plane", "mesh"});
  o.material = r.any_string("material");
  if (!materials.count(o.material))
    r.fail("material", "no material named \"" + o.material + "\" in \"materials\"");
  if (type == "sphere") {
    o.type = Object::Type::sphere;
    if (r.has("center")) o.center = r.vec3("center");
    o.radius = r.number("radius", 0, kBig, true, "in (0, 1e6]");
    if (r.has("segments")) {
      o.segments_phi = r.integer("segments", 8, 4096);
      o.segments_theta = std::max(4, o.segments_phi / 2);
    }
  } else if (type == "plane") {
    o.type = Object::Type::plane;
    if (r.has("center")) o.center = r.vec3("center");
    if (r.has("normal")) o.normal = glm::normalize(r.vec3("normal", true));
    if (r.has("tangent")) o.tangent = r.vec3("tangent", true);
    if (r.has("size")) {
      const json& s = r.at("size");
      auto ok = [](const json& x) {
        return x.is_number() && x.get<double>() > 0 && x.get<double>() <= kBig;
      };
      if (!s.is_array() || s.size() != 2 || !ok(s[0]) || !ok(s[1]))
        r.fail("size", "expected [width, height], both in (0, 1e6], found " + s.dump());
      o.size[0] = s[0].get<double>();
      o.size[1] = s[1].get<double>();
    }
    // the tangent, made orthogonal to the normal
    Vec3<double> t = glm::normalize(o.tangent);
    t = t - o.normal * glm::dot(o.normal, t);
    if (glm::length(t) < 1e-6) r.fail("tangent", "parallel to the plane's normal");
    o.tangent = glm::normalize(t);
  } else {
    o.type = Object::Type::mesh;
    o.file = resolve(r.any_string("file"), scene_file, paths, r.path("file"));
    if (r.has("translate")) o.translate = r.vec3("translate");
    if (r.has("scale")) o.scale = r.number("scale", 0, kBig, true, "in (0, 1e6]");
  }
  r.reject_unknown();
  return o;
}

Light read_light(Reader r) {
  Light l;
  const std::string type = r.string("type", {"point", "directional"});
  if (type == "point") {
    l.type = Light::Type::point;
    l.position = r.vec3("position");
    l.intensity = r.rgb("intensity", 0, kBig, false, "in [0, 1e6] (W/sr)");
  } else {
    l.type = Light::Type::directional;
    l.direction = glm::normalize(r.vec3("direction", true));
    l.intensity = r.rgb("irradiance", 0, kBig, false, "in [0, 1e6] (W/m^2)");
  }
  if (r.has("shadows")) l.shadows = r.boolean("shadows");
  r.reject_unknown();
  return l;
}

ShadowOptions read_shadow(Reader r) {
  ShadowOptions s;
  if (r.has("resolution")) s.resolution = r.integer("resolution", 16, 8192);
  if (r.has("pcf")) {
    s.pcf = r.integer("pcf", 1, 15);
    if (s.pcf % 2 == 0)
      r.fail("pcf", "expected an odd kernel size (1, 3, 5, ...), found " + std::to_string(s.pcf));
  }
  if (r.has("bias")) s.bias = r.number("bias", 0, 100, false, "in [0, 100] (shadow-map texels)");
  if (r.has("slope_bias")) s.slope_bias = r.number("slope_bias", 0, 100, false, "in [0, 100]");
  r.reject_unknown();
  return s;
}

}  // namespace

std::vector<std::string> Scene::used_materials() const {
  std::vector<std::string> out;
  for (const auto& o : objects)
    if (std::find(out.begin(), out.end(), o.material) == out.end()) out.push_back(o.material);
  return out;
}

void Scene::bounds(Vec3<double>& center, double& radius) const {
  Vec3<double> lo(1e300), hi(-1e300);
  auto add = [&](const Vec3<double>& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  for (const auto& o : objects) {
    if (o.type == Object::Type::sphere) {
      add(o.center - Vec3<double>(o.radius));
      add(o.center + Vec3<double>(o.radius));
    } else if (o.type == Object::Type::plane) {
      const Vec3<double> b = glm::cross(o.normal, o.tangent);
      for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5})
          add(o.center + o.tangent * (sx * o.size[0]) + b * (sy * o.size[1]));
    } else {
      // meshes: a box of the scale around the translation (the rasterizer bounds the triangles
      // themselves)
      add(o.translate - Vec3<double>(o.scale));
      add(o.translate + Vec3<double>(o.scale));
    }
  }
  if (objects.empty()) {
    lo = Vec3<double>(-1);
    hi = Vec3<double>(1);
  }
  center = 0.5 * (lo + hi);
  radius = std::max(0.5 * glm::length(hi - lo), 1e-6);
}

namespace {

// The scene's "materials": each a file name (resolved as the path policy allows) or a material
// object, under a key that becomes a GLSL identifier.
std::map<std::string, Material> read_materials(Reader& r, const std::string& src,
                                               const std::filesystem::path& source,
                                               PathPolicy paths) {
  std::map<std::string, Material> materials;
  const json& mats = r.at("materials");
  if (!mats.is_object() || mats.empty())
    r.fail("materials", "expected an object {name: material file or material JSON}");
  for (auto it = mats.begin(); it != mats.end(); ++it) {
    const std::string key = "materials." + it.key();
    // keys become GLSL identifiers (m_<key>), so they must be identifiers themselves
    const bool identifier = !it.key().empty() && it.key().size() <= 64 &&
                            std::all_of(it.key().begin(), it.key().end(), [](char ch) {
                              return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                                     (ch >= '0' && ch <= '9') || ch == '_';
                            });
    if (!identifier)
      throw core::InputError(src, "key \"" + key + "\"",
                             "material names may use only letters, digits and '_' (at most 64)");
    if (it->is_string()) {
      const auto file = resolve(it->get<std::string>(), source, paths, key);
      try {
        materials.emplace(it.key(), load_material(file));
      } catch (const core::InputError& e) {
        throw core::InputError(src, "key \"" + key + "\"", e.what());
      }
    } else if (it->is_object()) {
      materials.emplace(it.key(), material_from_json(*it, src + " (" + key + ")"));
    } else {
      throw core::InputError(src, "key \"" + key + "\"",
                             "expected a material file name or a material object");
    }
  }
  return materials;
}

// The scene's "environment": a lat-long image file or the procedural sky, and its scale.
Environment read_environment(Reader e, const std::filesystem::path& source,
                             const ImageLoader& load_image, PathPolicy paths) {
  Environment env;
  if (e.has("file")) {
    const auto file = resolve(e.any_string("file"), source, paths, "environment.file");
    env.radiance = load_image(file);
    env.source = file.string();
    if (env.radiance.width < 2 || env.radiance.height < 2 || env.radiance.width > 16384 ||
        env.radiance.height > 16384)
      e.fail("file", "the environment image must be between 2 x 2 and 16384 x 16384, found " +
                         std::to_string(env.radiance.width) + " x " +
                         std::to_string(env.radiance.height));
  } else if (e.has("procedural")) {
    e.string("procedural", {"sky"});
    env.radiance = procedural_sky(256);
    env.source = "procedural:sky";
  } else {
    e.fail("", "needs \"file\" (a lat-long EXR) or \"procedural\": \"sky\"");
  }
  if (e.has("scale")) env.scale = e.number("scale", 0, kBig, false, "in [0, 1e6]");
  e.reject_unknown();
  return env;
}

}  // namespace

Scene parse_scene(const json& j, const std::filesystem::path& source, const ImageLoader& load_image,
                  PathPolicy paths) {
  const std::string src = source.string();
  Reader r(j, src, "");
  Scene s;
  s.source = source;
  s.name = r.has("name") ? r.any_string("name") : source.stem().string();
  if (r.has("camera")) s.camera = read_camera(Reader(r.at("camera"), src, "camera"));
  s.materials = read_materials(r, src, source, paths);
  std::set<std::string> names;
  for (const auto& [k, v] : s.materials) names.insert(k);
  const json& objs = r.at("objects");
  if (!objs.is_array() || objs.empty()) r.fail("objects", "expected a non-empty array of objects");
  for (std::size_t i = 0; i < objs.size(); ++i)
    s.objects.push_back(read_object(Reader(objs[i], src, "objects[" + std::to_string(i) + "]"),
                                    source, names, paths));
  if (r.has("lights")) {
    const json& ls = r.at("lights");
    if (!ls.is_array()) r.fail("lights", "expected an array of lights");
    if (ls.size() > kMaxLights)
      r.fail("lights", "at most " + std::to_string(kMaxLights) + " lights, found " +
                           std::to_string(ls.size()));
    for (std::size_t i = 0; i < ls.size(); ++i)
      s.lights.push_back(read_light(Reader(ls[i], src, "lights[" + std::to_string(i) + "]")));
  }
  if (r.has("environment"))
    s.environment = read_environment(Reader(r.at("environment"), src, "environment"), source,
                                     load_image, paths);
  if (r.has("shadow_map")) s.shadow = read_shadow(Reader(r.at("shadow_map"), src, "shadow_map"));
  if (r.has("background")) s.background = r.rgb("background", 0, kBig, false, "in [0, 1e6]");
  r.reject_unknown();
  if (s.lights.empty() && !s.environment)
    r.fail("lights", "the scene has neither lights nor an environment");
  return s;
}

Scene load_scene(const std::filesystem::path& file, const ImageLoader& load_image,
                 PathPolicy paths) {
  return parse_scene(core::load_json(file), file, load_image, paths);
}

Image procedural_sky(int width) {
  const int w = width, h = std::max(2, width / 2);
  Image img(w, h, 3);
  const Vec3<double> sun = glm::normalize(Vec3<double>(-0.5, 0.6, 0.45));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double theta = (y + 0.5) / h * core::kPi, phi = ((x + 0.5) / w - 0.5) * 2 * core::kPi;
      // inverse of u = 0.5 + atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi
      const Vec3<double> d(std::sin(theta) * std::sin(phi), std::cos(theta),
                           -std::sin(theta) * std::cos(phi));
      Rgb<double> c;
      if (d.y >= 0) {
        const double t = std::pow(1 - d.y, 3.0);
        c = Rgb<double>(0.25, 0.45, 0.9) * (1 - t) + Rgb<double>(0.9, 0.9, 0.95) * t;
      } else {
        c = Rgb<double>(0.18, 0.15, 0.12) * (0.6 + 0.4 * std::exp(8 * d.y));  // ground
      }
      const double cs = glm::dot(d, sun);
      c += Rgb<double>(30, 26, 20) * std::exp((cs - 1) / 0.0015);  // a sun disc a few degrees wide
      float* p = img.at(x, y);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(c[k]);
    }
  return img;
}

std::vector<std::string> builtin_scene_names() {
  return {"sphere_point", "sphere_env", "material_grid"};
}

std::string builtin_scene_description(const std::string& name) {
  if (name == "sphere_point")
    return "red plastic sphere on a white plane, one point light casting a shadow";
  if (name == "sphere_env")
    return "the same sphere and plane under the procedural sky (reflection mapping), plus a "
           "shadowing sun";
  if (name == "material_grid")
    return "the built-in materials side by side under a directional light and the sky; back "
           "row, left to right: gold_beckmann_smith, gold_ggx, brushed_aluminium, "
           "brushed_aluminium_ggx; front row: copper_v_cavity, red_plastic, schlick_ceramic, "
           "glass_gaussian";
  throw std::invalid_argument("no built-in scene named \"" + name + "\"");
}

Scene builtin_scene(const std::string& name) {
  builtin_scene_description(name);  // throws for unknown names
  const auto mat = [](const char* file) {
    return load_material(measured::data_dir() / "materials" / file);
  };
  Scene s;
  s.name = name;
  s.source = "builtin:" + name;
  s.camera.position = {0, 1.6, 5.2};
  s.camera.target = {0, 0.55, 0};
  s.camera.fov_y_deg = 38;
  s.camera.width = 320;
  s.camera.height = 240;
  s.materials.emplace("floor", mat("lambert_white.json"));
  Object floor;
  floor.type = Object::Type::plane;
  floor.material = "floor";
  floor.center = {0, -0.5, 0};
  floor.size[0] = floor.size[1] = 8;
  if (name == "sphere_point" || name == "sphere_env") {
    s.materials.emplace("sphere", mat("red_plastic.json"));
    Object ball;
    ball.material = "sphere";
    ball.center = {0, 0.5, 0};
    ball.radius = 1;
    s.objects = {ball, floor};
    if (name == "sphere_point") {
      Light l;
      l.type = Light::Type::point;
      l.position = {2.5, 4.5, 2.5};
      l.intensity = Rgb<double>(30);
      s.lights = {l};
    } else {
      Environment env;
      env.radiance = procedural_sky(256);
      env.source = "procedural:sky";
      s.environment = std::move(env);
      Light sun;
      sun.type = Light::Type::directional;
      sun.direction = glm::normalize(Vec3<double>(0.5, -0.6, -0.45));  // from the sky's sun
      sun.intensity = Rgb<double>(2.0, 1.8, 1.5);
      s.lights = {sun};
    }
  } else {
    // two rows of four: Beckmann and GGX of the same metal stand side by side
    const char* files[] = {"gold_beckmann_smith.json", "gold_ggx.json",
                           "brushed_aluminium.json",   "brushed_aluminium_ggx.json",
                           "copper_v_cavity.json",     "red_plastic.json",
                           "schlick_ceramic.json",     "glass_gaussian.json"};
    for (int i = 0; i < 8; ++i) {
      // keyed by its file's name, which the pruning report and the shader's functions show
      const std::string key = std::filesystem::path(files[i]).stem().string();
      s.materials.emplace(key, mat(files[i]));
      Object b;
      b.material = key;
      b.radius = 0.42;
      b.center = {(i % 4 - 1.5) * 1.0, 0.0, (i / 4) * 1.0 - 0.5};
      b.segments_phi = 64;
      b.segments_theta = 32;
      s.objects.push_back(b);
    }
    floor.center = {0, -0.42, 0};
    s.objects.push_back(floor);
    s.camera.position = {0, 2.9, 4.4};
    s.camera.target = {0, -0.1, 0};
    s.camera.fov_y_deg = 40;
    Light l;
    l.type = Light::Type::directional;
    l.direction = glm::normalize(Vec3<double>(-0.4, -1, -0.5));
    l.intensity = Rgb<double>(2.5);
    s.lights = {l};
    Environment env;
    env.radiance = procedural_sky(128);
    env.source = "procedural:sky";
    env.scale = 0.5;
    s.environment = std::move(env);
  }
  return s;
}

void replace_materials(Scene& s, const Material& m) {
  s.materials.clear();
  s.materials.emplace("material", m);
  for (auto& o : s.objects) o.material = "material";
}

}  // namespace brdfkit::render
