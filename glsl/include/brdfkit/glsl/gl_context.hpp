// A headless OpenGL context: EGL on the surfaceless platform (Mesa), or the EGL device platform,
// with no display; OSMesa (libOSMesa.so.8, loaded at run time) is the fallback when EGL cannot
// make a context. GL entry points are loaded from whichever made the context. With Mesa's
// llvmpipe this gives GL 4.5 core (and, through EGL, GLES 3.2) on any machine, GPU or not.
// The environment variable BRDFKIT_GL_BACKEND=egl|osmesa forces one backend.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace brdfkit::glsl {

namespace detail {
struct GlApi;
}

class GlContext {
 public:
  enum class Api { gl45_core, gles32 };
  enum class Backend { automatic, egl, osmesa };
  /// nullptr (and the reasons in *why) when no backend can make a context. automatic: EGL, then
  /// OSMesa (GL 4.5 core only), unless BRDFKIT_GL_BACKEND says otherwise. One context at a time
  /// is current; GL calls go to the one created last.
  static std::unique_ptr<GlContext> create(Api api, std::string* why, Backend backend = Backend::automatic);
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
  void* display_ = nullptr;  // EGL
  void* context_ = nullptr;  // EGL or OSMesa
  void* osmesa_ = nullptr;   // the dlopen handle
  std::vector<unsigned char> buffer_;  // OSMesa's (unused) default framebuffer
  Api api_ = Api::gl45_core;
  Backend backend_ = Backend::egl;
  std::unique_ptr<detail::GlApi> gl_;
};

/// Compiles and links; throws std::runtime_error with the driver's log.
unsigned compile_program(const std::string& vertex, const std::string& fragment);

/// A full-screen pass that evaluates `expression` (GLSL, using vec3 wi and vec3 wo, yielding a
/// vec4) at each of the given direction pairs, read back as RGBA32F. The pairs are uploaded as
/// RGBA32F textures and read with texelFetch, so GPU and CPU see identical inputs.
/// `library` is spliced after the #version line; `blocks` are (uniform block name, std140 data).
struct Pair {
  float wi[3], wo[3];
};
std::vector<float> evaluate_pairs(const std::string& version_line, const std::string& library,
                                  const std::string& expression, const std::vector<Pair>& pairs,
                                  const std::vector<std::pair<std::string, std::vector<float>>>& blocks = {});

}  // namespace brdfkit::glsl
