// A headless OpenGL context: EGL on the surfaceless platform (Mesa), or the EGL device platform,
// with no display; OSMesa (libOSMesa.so.8, loaded at run time) is the fallback when EGL cannot
// make a context. GL entry points are loaded from whichever made the context. With Mesa's
// llvmpipe this gives GL 4.5 core (and, through EGL, GLES 3.2) on any machine, GPU or not.
// The environment variable BRDFKIT_GL_BACKEND=egl|osmesa forces one backend; any other value is
// an error (no context, and why says so).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace brdfkit::gl {

struct GlApi;

class GlContext {
 public:
  enum class Api { gl45_core, gles32 };
  enum class Backend { automatic, egl, osmesa };
  /// nullptr (and the reasons in *why) when no backend can make a context. automatic: EGL, then
  /// OSMesa (GL 4.5 core only), unless BRDFKIT_GL_BACKEND says otherwise. One context at a time
  /// is current; GL calls go to the one created last.
  static std::unique_ptr<GlContext> create(Api api, std::string* why,
                                           Backend backend = Backend::automatic);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  std::string renderer() const;  ///< GL_RENDERER / GL_VERSION (backend)
  Api api() const { return api_; }
  Backend backend() const { return backend_; }

 private:
  GlContext();
  bool init_egl(Api api, std::string* why);
  bool init_osmesa(std::string* why);
  void* display_ = nullptr;            // EGL
  void* context_ = nullptr;            // EGL or OSMesa
  void* osmesa_ = nullptr;             // the dlopen handle
  std::vector<unsigned char> buffer_;  // OSMesa's (unused) default framebuffer
  Api api_ = Api::gl45_core;
  Backend backend_ = Backend::egl;
  std::unique_ptr<GlApi> gl_;
};

/// Compiles and links; throws std::runtime_error with the driver's log.
unsigned compile_program(const std::string& vertex, const std::string& fragment);

/// A full-screen pass that evaluates `expression` (GLSL, using vec3 wi and vec3 wo, yielding a
/// vec4) at each of the given direction pairs, read back as RGBA32F. The pairs are uploaded as
/// RGBA32F textures and read with texelFetch, so GPU and CPU see identical inputs.
/// `library` is spliced after the #version line; `blocks` fill uniform blocks (std140 data) and
/// `uniforms` set loose float/vec2/vec3/vec4 uniforms (1 to 4 values). A block or uniform the
/// program does not have is an error (std::runtime_error), so a harness cannot set nothing.
struct Pair {
  float wi[3], wo[3];
};
struct UniformBlock {
  std::string name;
  std::vector<float> data;  ///< std140 contents
  /// -1: the harness assigns the binding (glUniformBlockBinding). Otherwise the binding the shader
  /// declares with layout(binding = N): the buffer is bound there and the program is left as
  /// compiled, so a shader whose declared binding is wrong reads no data.
  int binding = -1;
};
struct Uniform {
  std::string name;
  std::vector<float> value;
};
std::vector<float> evaluate_pairs(const std::string& version_line, const std::string& library,
                                  const std::string& expression, const std::vector<Pair>& pairs,
                                  const std::vector<UniformBlock>& blocks = {},
                                  const std::vector<Uniform>& uniforms = {});

}  // namespace brdfkit::gl
