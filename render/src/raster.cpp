#include "brdfkit/gl/api.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "brdfkit/core/error.hpp"
#include "brdfkit/gl/context.hpp"
#include "brdfkit/render/mesh.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"

namespace brdfkit::render {
namespace {

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    throw std::runtime_error(std::string("GL error ") + std::to_string(e) + " in " + where);
}

// Every GL object of one render, deleted when it goes out of scope, also when a throw leaves early.
struct GlObjects {
  std::vector<GLuint> programs, buffers, vertex_arrays, textures, framebuffers, renderbuffers;
  GlObjects() = default;
  GlObjects(const GlObjects&) = delete;
  GlObjects& operator=(const GlObjects&) = delete;
  ~GlObjects() {
    for (GLuint p : programs) glDeleteProgram(p);
    auto del = [](void (*f)(GLsizei, const GLuint*), const std::vector<GLuint>& v) {
      if (!v.empty()) f(static_cast<GLsizei>(v.size()), v.data());
    };
    del(glDeleteBuffers, buffers);
    del(glDeleteVertexArrays, vertex_arrays);
    del(glDeleteTextures, textures);
    del(glDeleteFramebuffers, framebuffers);
    del(glDeleteRenderbuffers, renderbuffers);
  }
  GLuint program(GLuint p) { return programs.emplace_back(p); }
  GLuint buffer() { return make(glGenBuffers, buffers); }
  GLuint vertex_array() { return make(glGenVertexArrays, vertex_arrays); }
  GLuint texture() { return make(glGenTextures, textures); }
  GLuint framebuffer() { return make(glGenFramebuffers, framebuffers); }
  GLuint renderbuffer() { return make(glGenRenderbuffers, renderbuffers); }

 private:
  static GLuint make(void (*gen)(GLsizei, GLuint*), std::vector<GLuint>& v) {
    GLuint id = 0;
    gen(1, &id);
    return v.emplace_back(id);
  }
};

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
};

GpuMesh upload(GlObjects& gl, const Mesh& m) {
  GpuMesh g;
  std::vector<float> interleaved;
  interleaved.reserve(m.vertices() * 9);
  for (std::size_t i = 0; i < m.vertices(); ++i)
    for (const auto* a : {&m.position, &m.normal, &m.tangent})
      for (int k = 0; k < 3; ++k) interleaved.push_back((*a)[3 * i + static_cast<std::size_t>(k)]);
  g.vao = gl.vertex_array();
  glBindVertexArray(g.vao);
  g.vbo = gl.buffer();
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
               interleaved.data(), GL_STATIC_DRAW);
  for (GLuint a = 0; a < 3; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                          reinterpret_cast<void*>(static_cast<std::size_t>(a) * 3 * sizeof(float)));
  }
  g.ebo = gl.buffer();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.index.size() * sizeof(unsigned)),
               m.index.data(), GL_STATIC_DRAW);
  g.count = static_cast<GLsizei>(m.index.size());
  glBindVertexArray(0);
  return g;
}

GLuint texture(GlObjects& gl, int w, int h, GLenum internal, GLenum format, const float* data,
               bool linear, bool wrap_u) {
  const GLuint t = gl.texture();
  glBindTexture(GL_TEXTURE_2D, t);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, linear ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, linear ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_u ? GL_REPEAT : GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal), w, h, 0, format, GL_FLOAT, data);
  return t;
}

GLuint image_texture(GlObjects& gl, const Image& img, bool linear, bool wrap_u) {
  if (img.channels != 3) throw std::invalid_argument("expected a 3-channel image");
  return texture(gl, img.width, img.height, GL_RGB32F, GL_RGB, img.data.data(), linear, wrap_u);
}

glm::mat4 to_f(const glm::dmat4& m) {
  return glm::mat4(m);
}

struct ShadowView {
  glm::dmat4 view_projection{1};
  glm::vec4 light{0};
  double texel = 0;  ///< extent of the map in world units (directional) or per unit distance
                     ///< (point); / res per texel
};

ShadowView shadow_view(const Light& l, const std::vector<Mesh>& meshes, const Vec3<double>& c,
                       double r) {
  ShadowView v;
  if (l.type == Light::Type::directional) {
    const Vec3<double> d = l.direction;
    const Vec3<double> up = std::abs(d.y) < 0.9 ? Vec3<double>(0, 1, 0) : Vec3<double>(1, 0, 0);
    const glm::dmat4 view = glm::lookAt(c - d * (2 * r), c, up);
    v.view_projection = glm::ortho(-r, r, -r, r, 0.9 * r, 3.1 * r) * view;
    v.light = glm::vec4(glm::vec3(d), 0.0f);
    v.texel = 2 * r;
    return v;
  }
  const Vec3<double> lp = l.position;
  const Vec3<double> axis = glm::normalize(c - lp);
  double max_angle = 0, far = 0;
  for (const auto& m : meshes)
    for (std::size_t i = 0; i < m.vertices(); ++i) {
      const Vec3<double> p(m.position[3 * i], m.position[3 * i + 1], m.position[3 * i + 2]);
      const Vec3<double> d = p - lp;
      const double len = glm::length(d);
      if (len <= 0) continue;
      max_angle = std::max(max_angle, std::acos(std::clamp(glm::dot(d / len, axis), -1.0, 1.0)));
      far = std::max(far, len);
    }
  if (max_angle > 80 * core::kPi / 180)
    throw std::invalid_argument(
        "a point light sees the scene over more than 160 degrees; its shadow would need a cube map "
        "(move the light away from the scene, or set \"shadows\": false)");
  const Vec3<double> up = std::abs(axis.y) < 0.9 ? Vec3<double>(0, 1, 0) : Vec3<double>(1, 0, 0);
  const glm::dmat4 view = glm::lookAt(lp, lp + axis, up);
  const double fov = 2 * max_angle * 1.02 + 1e-3;
  // the near plane must not clip the inside of a large triangle whose vertices are all farther
  // away; the map stores linear distance, so a small near plane costs no depth precision there
  v.view_projection = glm::perspective(fov, 1.0, 1e-4 * far, far * 1.05) * view;
  v.texel = 2 * std::tan(fov / 2);
  v.light = glm::vec4(glm::vec3(lp), 1.0f);
  return v;
}

const char* kBackgroundVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)";
const char* kBackgroundFragment = R"(#version 330 core
// the camera ray through the pixel centre, as the reference renderer casts it
uniform vec3 bk_forward;
uniform vec3 bk_right;  // right * tan(fov / 2) * aspect
uniform vec3 bk_up;     // up * tan(fov / 2)
uniform vec2 bk_size;
uniform int bk_has_environment;
uniform sampler2D bk_environment;
uniform float bk_environment_scale;
uniform vec3 bk_background;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_position;
layout(location = 2) out vec4 o_normal;
layout(location = 3) out vec4 o_tangent;
void main() {
  vec2 ndc = 2.0 * gl_FragCoord.xy / bk_size - 1.0;
  vec3 d = normalize(bk_forward + ndc.x * bk_right + ndc.y * bk_up);
  vec3 c = bk_background;
  if (bk_has_environment != 0) {
    vec2 uv = vec2(d.x * d.x + d.z * d.z < 1.0e-12 ? 0.5 : 0.5 + atan(d.x, -d.z) * 0.159154943, acos(clamp(d.y, -1.0, 1.0)) * 0.318309886);
    c = bk_environment_scale * texture(bk_environment, uv).rgb;
  }
  o_color = vec4(c, 1.0);
  o_position = vec4(0.0);
  o_normal = vec4(0.0);
  o_tangent = vec4(0.0);
}
)";

Image read_attachment(int index, int w, int h, int channels) {
  std::vector<float> rgba(static_cast<std::size_t>(4) * w * h);
  glReadBuffer(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + index));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  Image img(w, h, channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float* src =
          &rgba[(static_cast<std::size_t>(h - 1 - y) * w + x) * 4];  // GL rows are bottom-up
      std::copy(src, src + channels, img.at(x, y));
    }
  return img;
}

struct Bounds {
  Vec3<double> centre;
  double radius;
};
/// The bounding sphere of the triangles themselves.
Bounds mesh_bounds(const std::vector<Mesh>& meshes) {
  Vec3<double> lo(1e300), hi(-1e300);
  for (const auto& m : meshes)
    for (std::size_t i = 0; i < m.vertices(); ++i) {
      const Vec3<double> p(m.position[3 * i], m.position[3 * i + 1], m.position[3 * i + 2]);
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  return {0.5 * (lo + hi), std::max(0.5 * glm::length(hi - lo), 1e-6)};
}

struct ShadowMap {
  GLuint tex = 0, fbo = 0, depth = 0;
  int res = 1;
  ShadowView view;
  bool active = false;
};

/// One map per shadow slot of the shader, with the view of the light that uses it; the mask
/// of active slots. Throws InputError for a light no shadow view can be built for.
std::vector<ShadowMap> plan_shadow_maps(const Scene& s, const SceneShader& sh,
                                        const std::vector<Mesh>& meshes, const Bounds& b,
                                        int& shadow_mask) {
  std::vector<ShadowMap> maps(static_cast<std::size_t>(sh.shadow_maps));
  shadow_mask = 0;
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const int slot = sh.shadow_slot[i];
    if (slot < 0 || !s.lights[i].shadows) continue;
    ShadowMap& m = maps[static_cast<std::size_t>(slot)];
    m.active = true;
    m.res = s.shadow.resolution;
    try {
      m.view = shadow_view(s.lights[i], meshes, b.centre, b.radius);
    } catch (const std::invalid_argument& e) {
      throw core::InputError(s.source.string(), "key \"lights[" + std::to_string(i) + "]\"",
                             e.what());
    }
    shadow_mask |= 1 << slot;
  }
  return maps;
}

/// The albedo table row of each material the shader emits (null for the full shader's unused
/// materials); throws if the tables were built for another version of a material.
std::vector<const std::vector<Rgb<double>>*> albedo_rows_of(const SceneShader& sh,
                                                            const ShadingTables& t) {
  std::vector<const std::vector<Rgb<double>>*> rows(sh.materials.size(), nullptr);
  for (std::size_t m = 0; m < sh.materials.size(); ++m) {
    const auto it = std::find(t.materials.begin(), t.materials.end(), sh.materials[m]);
    if (it == t.materials.end() || t.albedo.empty()) continue;
    const auto row = static_cast<std::size_t>(it - t.materials.begin());
    if (t.albedo_of[row] != material_fingerprint(sh.emitted[m]))
      throw std::invalid_argument(
          "render_raster: the shading tables of material \"" + sh.materials[m] +
          "\" belong to another version of it; build them with shading_tables(scene, overrides)");
    rows[m] = &t.albedo[row];
  }
  return rows;
}

/// Shadow map textures, and framebuffers for the active ones; slots of absent lights (full
/// shader) get a 1 x 1 map, masked off.
void create_shadow_targets(GlObjects& gl, std::vector<ShadowMap>& maps) {
  for (auto& m : maps) {
    const float far_depth = 1e30f;
    std::vector<float> init(static_cast<std::size_t>(m.res) * m.res, far_depth);
    m.tex = texture(gl, m.res, m.res, GL_R32F, GL_RED, init.data(), false, false);
    if (!m.active) continue;
    m.depth = gl.renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, m.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, m.res, m.res);
    m.fbo = gl.framebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.tex, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("shadow framebuffer incomplete");
  }
  check_gl("shadow setup");
}

/// The albedo table, one row per emitted material (zeros where it has none).
GLuint albedo_texture(GlObjects& gl, const SceneShader& sh,
                      const std::vector<const std::vector<Rgb<double>>*>& albedo_rows) {
  const int rows = std::max<int>(1, static_cast<int>(sh.materials.size()));
  std::vector<float> table(static_cast<std::size_t>(kAlbedoTableSize) * rows * 3, 0.0f);
  for (std::size_t m = 0; m < sh.materials.size(); ++m) {
    if (!albedo_rows[m]) continue;
    for (int i = 0; i < kAlbedoTableSize; ++i)
      for (int k = 0; k < 3; ++k)
        table[(m * kAlbedoTableSize + static_cast<std::size_t>(i)) * 3 +
              static_cast<std::size_t>(k)] =
            static_cast<float>((*albedo_rows[m])[static_cast<std::size_t>(i)][k]);
  }
  return texture(gl, kAlbedoTableSize, rows, GL_RGB32F, GL_RGB, table.data(), false, false);
}

/// The main framebuffer: colour, position, normal and tangent (RGBA32F) and a float depth.
GLuint main_framebuffer(GlObjects& gl, int w, int h) {
  const GLuint fbo = gl.framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  for (int i = 0; i < 4; ++i) {
    const GLuint target = gl.texture();
    glBindTexture(GL_TEXTURE_2D, target);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i),
                           GL_TEXTURE_2D, target, 0);
  }
  const GLuint depth = gl.renderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLenum bufs[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                          GL_COLOR_ATTACHMENT3};
  glDrawBuffers(4, bufs);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("main framebuffer incomplete");
  return fbo;
}

/// The camera's view-projection, its depth range fitted to the scene's bounding sphere.
glm::mat4 camera_view_projection(const Camera& cam, const Bounds& b, int w, int h) {
  const double dist = glm::length(cam.position - b.centre);
  // depth is 32-bit float: a near plane at 1e-5 of the far one still resolves the scene
  const double far = dist + 1.05 * b.radius, near = std::max(dist - 1.05 * b.radius, 1e-5 * far);
  const glm::dmat4 view = glm::lookAt(cam.position, cam.target, cam.up);
  const glm::dmat4 proj =
      glm::perspective(cam.fov_y_deg * core::kPi / 180, double(w) / h, near, far);
  return to_f(proj * view);
}

/// The environment, irradiance and albedo-table textures the main program samples.
struct EnvironmentTextures {
  GLuint environment, irradiance, albedo;
};

/// The main program's uniforms that stay fixed for every frame; returns the texture unit of the
/// environment map (the background program samples it too).
int set_main_uniforms(GLuint prog, const Scene& s, const SceneShader& sh,
                      const std::vector<ShadowMap>& maps, int shadow_mask, const glm::mat4& vp,
                      const EnvironmentTextures& env) {
  const Camera& cam = s.camera;
  glUseProgram(prog);
  auto loc = [&](const std::string& name) { return glGetUniformLocation(prog, name.c_str()); };
  glUniformMatrix4fv(loc("bk_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniform3f(loc("bk_eye"), float(cam.position.x), float(cam.position.y), float(cam.position.z));
  int np = 0, nd = 0;
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    const std::string k = "[" + std::to_string(sh.light_slot[i]) + "]";
    if (l.type == Light::Type::point) {
      ++np;
      glUniform3f(loc("bk_point_position" + k), float(l.position.x), float(l.position.y),
                  float(l.position.z));
      glUniform3f(loc("bk_point_intensity" + k), float(l.intensity.x), float(l.intensity.y),
                  float(l.intensity.z));
    } else {
      ++nd;
      glUniform3f(loc("bk_directional_direction" + k), float(l.direction.x), float(l.direction.y),
                  float(l.direction.z));
      glUniform3f(loc("bk_directional_irradiance" + k), float(l.intensity.x), float(l.intensity.y),
                  float(l.intensity.z));
    }
  }
  glUniform1i(loc("bk_point_count"), np);
  glUniform1i(loc("bk_directional_count"), nd);
  glUniform1i(loc("bk_shadow_mask"), shadow_mask);
  glUniform1i(loc("bk_environment_on"), s.environment ? 1 : 0);
  glUniform1i(loc("bk_pcf_radius"), (s.shadow.pcf - 1) / 2);
  int unit = 0;
  for (std::size_t k = 0; k < maps.size(); ++k, ++unit) {
    const std::string n = std::to_string(k);
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, maps[k].tex);
    glUniform1i(loc("bk_shadow_map" + n), unit);
    const glm::mat4 svp = to_f(maps[k].view.view_projection);
    glUniformMatrix4fv(loc("bk_shadow_view_projection" + n), 1, GL_FALSE, glm::value_ptr(svp));
    glUniform4fv(loc("bk_shadow_light" + n), 1, glm::value_ptr(maps[k].view.light));
    glUniform4f(loc("bk_shadow_params" + n), float(maps[k].view.texel / maps[k].res),
                float(s.shadow.bias), float(s.shadow.slope_bias), float(maps[k].res));
  }
  const GLuint env_units[3] = {env.environment, env.irradiance, env.albedo};
  const char* env_names[3] = {"bk_environment", "bk_irradiance", "bk_albedo_table"};
  const int env_unit0 = unit;
  for (int k = 0; k < 3; ++k, ++unit) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, env_units[k]);
    glUniform1i(loc(env_names[k]), unit);
  }
  glUniform1f(loc("bk_environment_scale"), s.environment ? float(s.environment->scale) : 0.0f);
  check_gl("uniforms");
  return env_unit0;
}

/// The background program's uniforms: the camera's rays and the environment (or colour).
void set_background_uniforms(GLuint bg_prog, const Scene& s, int env_unit) {
  const Camera& cam = s.camera;
  const int w = cam.width, h = cam.height;
  glUseProgram(bg_prog);
  const Vec3<double> f = glm::normalize(cam.target - cam.position);
  const Vec3<double> r = glm::normalize(glm::cross(f, cam.up));
  const Vec3<double> u = glm::cross(r, f);
  const double th = std::tan(cam.fov_y_deg * core::kPi / 360), aspect = double(w) / h;
  auto set3 = [&](const char* n, const Vec3<double>& v) {
    glUniform3f(glGetUniformLocation(bg_prog, n), float(v.x), float(v.y), float(v.z));
  };
  set3("bk_forward", f);
  set3("bk_right", r * (th * aspect));
  set3("bk_up", u * th);
  set3("bk_background", s.background);
  glUniform2f(glGetUniformLocation(bg_prog, "bk_size"), float(w), float(h));
  glUniform1i(glGetUniformLocation(bg_prog, "bk_has_environment"), s.environment ? 1 : 0);
  glUniform1i(glGetUniformLocation(bg_prog, "bk_environment"), env_unit);
  glUniform1f(glGetUniformLocation(bg_prog, "bk_environment_scale"),
              s.environment ? float(s.environment->scale) : 0.0f);
}

/// What one frame draws with.
struct FramePrograms {
  GLuint main, shadow, background, empty_vao, fbo;
  GLint material_loc, object_loc;
};

/// Draws o.frames frames (shadow passes, background, objects); the median frame and shadow
/// pass times go into out.
void draw_frames(const Scene& s, const SceneShader& sh, const FramePrograms& p,
                 const std::vector<ShadowMap>& maps, const std::vector<GpuMesh>& gpu,
                 const RasterOptions& o, RenderBuffers& out) {
  std::vector<int> material_index;
  for (const auto& obj : s.objects)
    material_index.push_back(static_cast<int>(
        std::find(sh.materials.begin(), sh.materials.end(), obj.material) - sh.materials.begin()));
  glUseProgram(p.shadow);
  const GLint shadow_vp_loc = glGetUniformLocation(p.shadow, "bk_light_view_projection");
  const GLint shadow_light_loc = glGetUniformLocation(p.shadow, "bk_light");
  std::vector<double> frame_ms, shadow_ms;
  for (int frame = 0; frame < std::max(1, o.frames); ++frame) {
    const auto t0 = std::chrono::steady_clock::now();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glUseProgram(p.shadow);
    for (const auto& m : maps) {
      if (!m.active) continue;
      glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
      glViewport(0, 0, m.res, m.res);
      const float far_depth[4] = {1e30f, 0, 0, 0};
      glClearBufferfv(GL_COLOR, 0, far_depth);
      glClear(GL_DEPTH_BUFFER_BIT);
      const glm::mat4 svp = to_f(m.view.view_projection);
      glUniformMatrix4fv(shadow_vp_loc, 1, GL_FALSE, glm::value_ptr(svp));
      glUniform4fv(shadow_light_loc, 1, glm::value_ptr(m.view.light));
      for (const auto& g : gpu) {
        glBindVertexArray(g.vao);
        glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
      }
    }
    glFinish();
    const auto t1 = std::chrono::steady_clock::now();
    glBindFramebuffer(GL_FRAMEBUFFER, p.fbo);
    glViewport(0, 0, s.camera.width, s.camera.height);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(p.background);
    glBindVertexArray(p.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
    glUseProgram(p.main);
    for (std::size_t i = 0; i < gpu.size(); ++i) {
      glUniform1i(p.material_loc, material_index[i]);
      glUniform1f(p.object_loc, float(i + 1));
      glBindVertexArray(gpu[i].vao);
      glDrawElements(GL_TRIANGLES, gpu[i].count, GL_UNSIGNED_INT, nullptr);
    }
    glFinish();
    const auto t2 = std::chrono::steady_clock::now();
    frame_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    shadow_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  check_gl("draw");
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  out.frame_ms = median(frame_ms);
  out.shadow_ms = median(shadow_ms);
}

}  // namespace

RenderBuffers render_raster(const Scene& s, const ShadingTables& t, const SceneShader& sh,
                            const RasterOptions& o) {
  const int w = s.camera.width, h = s.camera.height;
  std::vector<Mesh> meshes;
  for (const auto& obj : s.objects) meshes.push_back(tessellate(obj));
  const Bounds bounds = mesh_bounds(meshes);
  // everything that can reject the scene comes before the first GL object
  int shadow_mask = 0;
  std::vector<ShadowMap> maps = plan_shadow_maps(s, sh, meshes, bounds, shadow_mask);
  const auto albedo_rows = albedo_rows_of(sh, t);

  GlObjects gl;
  FramePrograms p{};
  p.main = gl.program(gl::compile_program(sh.vertex, sh.fragment));
  p.shadow = gl.program(gl::compile_program(sh.shadow_vertex, sh.shadow_fragment));
  p.background = gl.program(gl::compile_program(kBackgroundVertex, kBackgroundFragment));
  std::vector<GpuMesh> gpu;
  for (const auto& m : meshes) gpu.push_back(upload(gl, m));
  p.empty_vao = gl.vertex_array();
  create_shadow_targets(gl, maps);

  // environment textures (dummies when the full shader runs without one)
  const float black[4] = {0, 0, 0, 0};
  EnvironmentTextures env{};
  if (s.environment) {
    env.environment = image_texture(gl, s.environment->radiance, true, true);
    env.irradiance = image_texture(gl, t.irradiance, true, true);
  } else {
    env.environment = texture(gl, 1, 1, GL_RGB32F, GL_RGB, black, true, true);
    env.irradiance = texture(gl, 1, 1, GL_RGB32F, GL_RGB, black, true, true);
  }
  env.albedo = albedo_texture(gl, sh, albedo_rows);
  p.fbo = main_framebuffer(gl, w, h);

  const int env_unit = set_main_uniforms(p.main, s, sh, maps, shadow_mask,
                                         camera_view_projection(s.camera, bounds, w, h), env);
  p.material_loc = glGetUniformLocation(p.main, "bk_material");
  p.object_loc = glGetUniformLocation(p.main, "bk_object");
  set_background_uniforms(p.background, s, env_unit);

  RenderBuffers out;
  draw_frames(s, sh, p, maps, gpu, o, out);
  out.color = read_attachment(0, w, h, 3);
  out.position = read_attachment(1, w, h, 4);
  out.normal = read_attachment(2, w, h, 4);
  out.tangent = read_attachment(3, w, h, 4);
  out.shadow_texel.assign(s.lights.size(), 0.0);
  out.shadow_view_projection.assign(s.lights.size(), glm::dmat4(1));
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const int slot = sh.shadow_slot[i];
    if (slot >= 0 && maps[static_cast<std::size_t>(slot)].active) {
      out.shadow_texel[i] = maps[static_cast<std::size_t>(slot)].view.texel;
      out.shadow_view_projection[i] =
          glm::dmat4(to_f(maps[static_cast<std::size_t>(slot)].view.view_projection));
    }
  }
  return out;
}

}  // namespace brdfkit::render
