#include "brdfkit/render/scene_shader.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "brdfkit/glsl/codegen.hpp"

namespace brdfkit::render {
namespace {

const char* kVertex = R"(#version 330 core
// brdfkit scene vertex shader: world-space positions, normals and tangents
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_tangent;
uniform mat4 bk_view_projection;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_tangent;
void main() {
  v_position = a_position;
  v_normal = a_normal;
  v_tangent = a_tangent;
  gl_Position = bk_view_projection * vec4(a_position, 1.0);
}
)";

const char* kShadowVertex = R"(#version 330 core
// brdfkit shadow pass: the scene from the light
layout(location = 0) in vec3 a_position;
uniform mat4 bk_light_view_projection;
out vec3 v_position;
void main() {
  v_position = a_position;
  gl_Position = bk_light_view_projection * vec4(a_position, 1.0);
}
)";

const char* kShadowFragment = R"(#version 330 core
// brdfkit shadow pass: light-space depth in world units (the distance to a point light, or the
// distance along a directional light's beam), so the bias is in world units too
in vec3 v_position;
uniform vec4 bk_light;  // xyz: position (point) or direction (directional); w: 1 point, 0 directional
layout(location = 0) out float o_depth;
void main() {
  o_depth = bk_light.w > 0.5 ? distance(v_position, bk_light.xyz) : dot(v_position, bk_light.xyz);
}
)";

// The shadow lookup: the notes' B P_L V_L M p (here M = identity: meshes are in world space),
// a bias against acne growing with tan(theta_i), and percentage-closer filtering over pcf x pcf
// texels of the depth comparison (not of the depth).
const char* kShadowLookup = R"(
float bk_shadow(sampler2D map, mat4 view_projection, vec4 light, vec4 prm, vec3 p, float cos_i) {
  // prm: x = world size of a texel (directional), or per unit distance (point); y = constant
  // bias and z = slope bias, both in texels; w = resolution
  vec4 c = view_projection * vec4(p, 1.0);
  vec2 uv = c.xy / c.w * 0.5 + 0.5;
  if (c.w <= 0.0 || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
  float depth = light.w > 0.5 ? distance(p, light.xyz) : dot(p, light.xyz);
  float texel = light.w > 0.5 ? prm.x * depth : prm.x;
  float ci = max(cos_i, 1.0e-4);
  float tan_i = min(sqrt(max(1.0 - ci * ci, 0.0)) / ci, 20.0);
  int r = bk_pcf_radius;
  // the receiver's depth changes by texel * tan(theta_i) per texel: the PCF taps reach r + 1/2 texels away
  float bias = texel * (prm.y + prm.z * (float(r) + 0.5) * tan_i);
  int res = int(prm.w);
  ivec2 base = ivec2(floor(uv * prm.w));
  float lit = 0.0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      ivec2 q = clamp(base + ivec2(dx, dy), ivec2(0), ivec2(res - 1));
      lit += depth - bias <= texelFetch(map, q, 0).r ? 1.0 : 0.0;
    }
  float n = float(2 * r + 1);
  return lit / (n * n);
}
)";

const char* kEnvironment = R"(
// lat-long lookup: u = 0.5 + atan(d.x, -d.z) / 2 pi, v = acos(d.y) / pi (row 0 = +y)
vec2 bk_latlong(vec3 d) {
  return vec2(d.x * d.x + d.z * d.z < 1.0e-12 ? 0.5 : 0.5 + atan(d.x, -d.z) * 0.159154943, acos(clamp(d.y, -1.0, 1.0)) * 0.318309886);
}
// A_spec(cos theta_o): linear interpolation in a 64-entry row per material
vec3 bk_specular_albedo(sampler2D table, int material, float mu) {
  float x = clamp(mu, 0.0, 1.0) * 63.0;
  int i = min(int(floor(x)), 62);
  float f = x - float(i);
  return mix(texelFetch(table, ivec2(i, material), 0).rgb, texelFetch(table, ivec2(i + 1, material), 0).rgb, f);
}
)";

std::string vec3_lit(const Rgb<double>& c) {
  return "vec3(" + glsl::literal(c.x) + ", " + glsl::literal(c.y) + ", " + glsl::literal(c.z) + ")";
}

/// The materials the shader emits (the used ones; full: all of the scene's, used first), with
/// the overrides applied; returns them renamed "m_<key>" for the GLSL library.
std::vector<Material> select_materials(const Scene& s, const SceneShaderOptions& o,
                                       SceneShader& out) {
  out.materials = s.used_materials();
  if (o.full)
    for (const auto& [k, m] : s.materials)
      if (std::find(out.materials.begin(), out.materials.end(), k) == out.materials.end())
        out.materials.push_back(k);
  for (const auto& [k, m] : s.materials)
    if (std::find(out.materials.begin(), out.materials.end(), k) == out.materials.end())
      out.skipped.push_back("material \"" + k + "\": no object uses it, not emitted");
  std::vector<Material> lib_mats;
  for (const auto& k : out.materials) {
    auto it = o.overrides.find(k);
    Material m = it != o.overrides.end() && !o.full ? it->second : s.materials.at(k);
    out.emitted.push_back(m);
    m.name = "m_" + k;  // scene keys are unique; material names need not be
    lib_mats.push_back(m);
  }
  return lib_mats;
}

struct LightCounts {
  int point = 0, directional = 0;
};

/// Each light's uniform slot and shadow-map slot (-1: none), what the pruned shader leaves out.
LightCounts assign_light_slots(const Scene& s, const SceneShaderOptions& o, SceneShader& out) {
  LightCounts n;
  for (const auto& l : s.lights) {
    out.light_slot.push_back(l.type == Light::Type::point ? n.point++ : n.directional++);
    out.shadow_slot.push_back(-1);
  }
  if (o.full && (n.point > kFullPointSlots || n.directional > kFullDirectionalSlots))
    throw std::invalid_argument("the full shader has " + std::to_string(kFullPointSlots) +
                                " point and " + std::to_string(kFullDirectionalSlots) +
                                " directional light slots; the scene has " +
                                std::to_string(n.point) + " and " + std::to_string(n.directional));
  for (std::size_t i = 0; i < s.lights.size(); ++i)
    if (s.lights[i].shadows || o.full)
      out.shadow_slot[i] =
          o.full ? (s.lights[i].type == Light::Type::point ? out.light_slot[i]
                                                           : kFullPointSlots + out.light_slot[i])
                 : out.shadow_maps++;
  if (o.full) out.shadow_maps = kFullPointSlots + kFullDirectionalSlots;
  out.environment = o.full || s.environment.has_value();
  if (!o.full) {
    if (n.point == 0) out.skipped.push_back("no point light: point-light code not emitted");
    if (n.directional == 0)
      out.skipped.push_back("no directional light: directional-light code not emitted");
    if (out.shadow_maps == 0)
      out.skipped.push_back("no light casts shadows: shadow-map code not emitted");
    for (std::size_t i = 0; i < s.lights.size(); ++i)
      if (!s.lights[i].shadows)
        out.skipped.push_back("light " + std::to_string(i) +
                              " casts no shadow: no shadow lookup for it");
    if (!s.environment) out.skipped.push_back("no environment: environment code not emitted");
  }
  return n;
}

/// Inputs, outputs, light and shadow uniforms, the shadow lookup and the environment helpers.
void emit_declarations(std::ostringstream& f, const Scene& s, const SceneShaderOptions& o,
                       const SceneShader& out, LightCounts n) {
  f << "in vec3 v_position;\nin vec3 v_normal;\nin vec3 v_tangent;\n"
       "uniform vec3 bk_eye;\nuniform int bk_material;\nuniform float bk_object;\n"
       "layout(location = 0) out vec4 o_color;\nlayout(location = 1) out vec4 o_position;\n"
       "layout(location = 2) out vec4 o_normal;\nlayout(location = 3) out vec4 o_tangent;\n";
  const int point_slots = o.full ? kFullPointSlots : n.point,
            dir_slots = o.full ? kFullDirectionalSlots : n.directional;
  if (point_slots)
    f << "uniform vec3 bk_point_position[" << point_slots << "];\nuniform vec3 bk_point_intensity["
      << point_slots << "];\n";
  if (dir_slots)
    f << "uniform vec3 bk_directional_direction[" << dir_slots
      << "];\nuniform vec3 bk_directional_irradiance[" << dir_slots << "];\n";
  if (o.full)
    f << "uniform int bk_point_count;\nuniform int bk_directional_count;\nuniform int "
         "bk_shadow_mask;\nuniform int bk_environment_on;\n";
  for (int k = 0; k < out.shadow_maps; ++k)
    f << "uniform sampler2D bk_shadow_map" << k << ";\nuniform mat4 bk_shadow_view_projection" << k
      << ";\nuniform vec4 bk_shadow_light" << k << ";\nuniform vec4 bk_shadow_params" << k << ";\n";
  if (out.shadow_maps) {
    if (o.full)
      f << "uniform int bk_pcf_radius;\n";
    else
      f << "const int bk_pcf_radius = " << (s.shadow.pcf - 1) / 2 << ";  // pcf " << s.shadow.pcf
        << " x " << s.shadow.pcf << "\n";
    f << kShadowLookup;
  }
  if (out.environment)
    f << "uniform sampler2D bk_environment;\nuniform sampler2D bk_irradiance;\nuniform sampler2D "
         "bk_albedo_table;\nuniform float bk_environment_scale;\n"
      << kEnvironment;
}

/// bk_f(wi, wo): the material switch (and bk_kd() for the environment's diffuse part).
void emit_material_switch(std::ostringstream& f, const std::vector<Material>& lib_mats,
                          const SceneShader& out) {
  f << "\nvec3 bk_f(vec3 wi, vec3 wo) {\n";
  if (lib_mats.size() == 1)
    f << "  return " << glsl::entry_point(lib_mats[0]) << "(wi, wo);\n";
  else {
    for (std::size_t i = 0; i < lib_mats.size(); ++i)
      f << "  if (bk_material == " << i << ") return " << glsl::entry_point(lib_mats[i])
        << "(wi, wo);\n";
    f << "  return vec3(0.0);\n";
  }
  f << "}\n";
  if (out.environment) {
    f << "vec3 bk_kd() {\n";
    for (std::size_t i = 0; i < out.emitted.size(); ++i)
      f << "  if (bk_material == " << i << ") return " << vec3_lit(out.emitted[i].params.kd)
        << ";\n";
    f << "  return vec3(0.0);\n}\n";
  }
}

/// One light's contribution in main(); guarded (full shader): only if the slot is in use.
void emit_light(std::ostringstream& f, bool point, int slot, int shadow, bool guarded) {
  const std::string k = std::to_string(slot);
  f << "  {  // " << (point ? "point" : "directional") << " light " << slot << "\n";
  if (guarded)
    f << "   if (" << slot << " < " << (point ? "bk_point_count" : "bk_directional_count")
      << ") {\n";
  if (point)
    f << "    vec3 d = bk_point_position[" << k
      << "] - v_position;\n    float d2 = dot(d, d);\n    vec3 w = d * inversesqrt(d2);\n"
      << "    vec3 E = bk_point_intensity[" << k << "] / d2;\n";
  else
    f << "    vec3 w = -bk_directional_direction[" << k
      << "];\n    vec3 E = bk_directional_irradiance[" << k << "];\n";
  f << "    vec3 wi = vec3(dot(w, t), dot(w, b), dot(w, n));\n    if (wi.z > 0.0) {\n";
  if (shadow >= 0) {
    const std::string sk = std::to_string(shadow);
    const std::string call = "bk_shadow(bk_shadow_map" + sk + ", bk_shadow_view_projection" + sk +
                             ", bk_shadow_light" + sk + ", bk_shadow_params" + sk +
                             ", v_position, abs(dot(ng, w)))";
    if (guarded)
      f << "      float vis = (bk_shadow_mask & " << (1 << shadow) << ") != 0 ? " << call
        << " : 1.0;\n";
    else
      f << "      float vis = " << call << ";\n";
    f << "      L += vis * bk_f(wi, wo) * wi.z * E;\n";
  } else {
    f << "      L += bk_f(wi, wo) * wi.z * E;\n";
  }
  f << "    }\n";
  if (guarded) f << "   }\n";
  f << "  }\n";
}

/// main(): the shading frame, every light, the environment, the G-buffer outputs.
void emit_main(std::ostringstream& f, const Scene& s, const SceneShaderOptions& o,
               const SceneShader& out) {
  f << R"(
void main() {
  vec3 n = normalize(v_normal);
  vec3 t = v_tangent - n * dot(n, v_tangent);
  float tl = length(t);
  if (!(tl > 1.0e-6)) {
    t = abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    t = t - n * dot(n, t);
    tl = length(t);
  }
  t = t / tl;
  vec3 b = cross(n, t);
  vec3 V = normalize(bk_eye - v_position);
  vec3 wo = vec3(dot(V, t), dot(V, b), dot(V, n));
  vec3 L = vec3(0.0);
)";
  if (out.shadow_maps)
    f << "  // the slope bias follows the true surface, not the interpolated normal\n"
         "  vec3 ng = cross(dFdx(v_position), dFdy(v_position));\n"
         "  ng = dot(ng, ng) > 0.0 ? normalize(ng) : n;\n";
  if (o.full) {
    for (int k = 0; k < kFullPointSlots; ++k) emit_light(f, true, k, k, true);
    for (int k = 0; k < kFullDirectionalSlots; ++k)
      emit_light(f, false, k, kFullPointSlots + k, true);
  } else {
    for (std::size_t i = 0; i < s.lights.size(); ++i)
      emit_light(f, s.lights[i].type == Light::Type::point, out.light_slot[i], out.shadow_slot[i],
                 false);
  }
  if (out.environment) {
    if (o.full) f << "  if (bk_environment_on != 0) {\n";
    f << "  {  // environment: reflection mapping weighted by the lobe's albedo, and diffuse "
         "irradiance\n"
         "    vec3 r = 2.0 * dot(n, V) * n - V;\n"
         "    L += bk_environment_scale * (texture(bk_environment, bk_latlong(r)).rgb * "
         "bk_specular_albedo(bk_albedo_table, bk_material, wo.z)\n"
         "                                 + bk_kd() * texture(bk_irradiance, "
         "bk_latlong(n)).rgb);\n  }\n";
    if (o.full) f << "  }\n";
  }
  f << R"(  o_color = vec4(L, 1.0);
  o_position = vec4(v_position, bk_object);
  o_normal = vec4(n, float(bk_material));
  o_tangent = vec4(t, 1.0);
}
)";
}

}  // namespace

SceneShader generate_scene_shader(const Scene& s, const SceneShaderOptions& o) {
  SceneShader out;
  out.full = o.full;
  out.vertex = kVertex;
  out.shadow_vertex = kShadowVertex;
  out.shadow_fragment = kShadowFragment;
  const std::vector<Material> lib_mats = select_materials(s, o, out);
  const LightCounts n = assign_light_slots(s, o, out);

  glsl::Options go;
  go.version_line = false;
  std::ostringstream f;
  f << "#version 330 core\n// brdfkit scene fragment shader for \"" << glsl::comment_text(s.name)
    << "\" (" << (o.full ? "full" : "pruned") << ")\n";
  f << glsl::generate_library(lib_mats, go);
  emit_declarations(f, s, o, out, n);
  emit_material_switch(f, lib_mats, out);
  emit_main(f, s, o, out);
  out.fragment = f.str();
  return out;
}

}  // namespace brdfkit::render
