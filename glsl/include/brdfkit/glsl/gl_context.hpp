// A headless OpenGL context: EGL on the surfaceless platform (Mesa), or the EGL device platform,
// no display and no loader (GL entry points from libOpenGL through glvnd). With Mesa's llvmpipe
// this gives GL 4.5 core and GLES 3.2 on any machine, GPU or not.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace brdfkit::glsl {

class GlContext {
 public:
  enum class Api { gl45_core, gles32 };
  /// nullptr (and the reason in *why) when no EGL implementation can make a context.
  static std::unique_ptr<GlContext> create(Api api, std::string* why);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  std::string renderer() const;  ///< GL_RENDERER / GL_VERSION
  Api api() const { return api_; }

 private:
  GlContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  Api api_ = Api::gl45_core;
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
