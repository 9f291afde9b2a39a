#define GL_GLEXT_PROTOTYPES 1
#include "brdfkit/glsl/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cmath>
#include <stdexcept>

namespace brdfkit::glsl {
namespace {

EGLDisplay open_display(std::string* why) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) {
    *why = "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)";
    return EGL_NO_DISPLAY;
  }
  // 1. Mesa's surfaceless platform
  EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  // 2. the device platform (the first device, software or GPU)
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (query_devices) {
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (query_devices(8, devices, &n) && n > 0) {
      d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
    }
  }
  *why = "no EGL display on the surfaceless or device platform (is libegl-mesa0 installed?)";
  return EGL_NO_DISPLAY;
}

GLuint compile(GLenum type, const std::string& src) {
  const GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[8192];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log);
  }
  return s;
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(Api api, std::string* why) {
  std::string reason;
  if (!why) why = &reason;
  EGLDisplay d = open_display(why);
  if (d == EGL_NO_DISPLAY) return nullptr;
  if (!eglBindAPI(api == Api::gles32 ? EGL_OPENGL_ES_API : EGL_OPENGL_API)) {
    *why = "eglBindAPI failed";
    eglTerminate(d);
    return nullptr;
  }
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, api == Api::gles32 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, config_attribs, &config, 1, &n) || n < 1) {
    // surfaceless contexts do not need a pbuffer-capable config
    const EGLint any[] = {EGL_RENDERABLE_TYPE, api == Api::gles32 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(d, any, &config, 1, &n) || n < 1) {
      *why = "no EGL config for the requested API";
      eglTerminate(d);
      return nullptr;
    }
  }
  const EGLint gl_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  const EGLint es_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2, EGL_NONE};
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, api == Api::gles32 ? es_attribs : gl_attribs);
  if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    *why = "eglCreateContext/eglMakeCurrent failed for " + std::string(api == Api::gles32 ? "GLES 3.2" : "GL 4.5 core");
    if (c != EGL_NO_CONTEXT) eglDestroyContext(d, c);
    eglTerminate(d);
    return nullptr;
  }
  std::unique_ptr<GlContext> ctx(new GlContext);
  ctx->display_ = d;
  ctx->context_ = c;
  ctx->api_ = api;
  return ctx;
}

GlContext::~GlContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
}

std::string GlContext::renderer() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", " + (v ? v : "?");
}

unsigned compile_program(const std::string& vertex, const std::string& fragment) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[8192];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error(std::string("link: ") + log);
  }
  return p;
}

std::vector<float> evaluate_pairs(const std::string& version_line, const std::string& library,
                                  const std::string& expression, const std::vector<Pair>& pairs,
                                  const std::vector<std::pair<std::string, std::vector<float>>>& blocks) {
  const int n = static_cast<int>(pairs.size());
  if (n == 0) return {};
  const int w = std::min(n, 256), h = (n + w - 1) / w;
  const bool es = version_line.find(" es") != std::string::npos;
  const std::string precision = es ? "precision highp float;\nprecision highp int;\nprecision highp sampler2D;\n" : "";
  const std::string vs = version_line + "\n" + precision +
                         "void main() {\n  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);\n"
                         "  gl_Position = vec4(p, 0.0, 1.0);\n}\n";
  const std::string fs = version_line + "\n" + precision + library +
                         "\nuniform sampler2D bk_wi_tex;\nuniform sampler2D bk_wo_tex;\nout vec4 bk_out;\n"
                         "void main() {\n  ivec2 p = ivec2(gl_FragCoord.xy);\n"
                         "  vec3 wi = texelFetch(bk_wi_tex, p, 0).xyz;\n  vec3 wo = texelFetch(bk_wo_tex, p, 0).xyz;\n"
                         "  bk_out = " + expression + ";\n}\n";
  // deleted on every way out, a throw included
  struct Objects {
    GLuint prog = 0, tex[3] = {0, 0, 0}, fbo = 0, vao = 0;
    std::vector<GLuint> ubos;
    ~Objects() {
      if (!ubos.empty()) glDeleteBuffers(static_cast<GLsizei>(ubos.size()), ubos.data());
      glDeleteVertexArrays(1, &vao);
      glDeleteFramebuffers(1, &fbo);
      glDeleteTextures(3, tex);
      glDeleteProgram(prog);
    }
  } o;
  o.prog = compile_program(vs, fs);
  const GLuint prog = o.prog;
  std::vector<float> wi(static_cast<std::size_t>(4 * w * h), 0), wo(wi.size(), 0);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      wi[static_cast<std::size_t>(4 * i + c)] = pairs[static_cast<std::size_t>(i)].wi[c];
      wo[static_cast<std::size_t>(4 * i + c)] = pairs[static_cast<std::size_t>(i)].wo[c];
    }
  GLuint* tex = o.tex;
  GLuint& fbo = o.fbo;
  GLuint& vao = o.vao;
  glGenTextures(3, tex);
  const float* src[2] = {wi.data(), wo.data()};
  for (int t = 0; t < 3; ++t) {
    glBindTexture(GL_TEXTURE_2D, tex[t]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, t < 2 ? src[t] : nullptr);
  }
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex[2], 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("RGBA32F framebuffer incomplete");
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glUseProgram(prog);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, tex[0]);
  glUniform1i(glGetUniformLocation(prog, "bk_wi_tex"), 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, tex[1]);
  glUniform1i(glGetUniformLocation(prog, "bk_wo_tex"), 1);
  std::vector<GLuint>& ubos = o.ubos;
  ubos.resize(blocks.size());
  if (!blocks.empty()) glGenBuffers(static_cast<GLsizei>(ubos.size()), ubos.data());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const GLuint idx = glGetUniformBlockIndex(prog, blocks[b].first.c_str());
    if (idx == GL_INVALID_INDEX) throw std::runtime_error("no uniform block " + blocks[b].first);
    glUniformBlockBinding(prog, idx, static_cast<GLuint>(b));
    glBindBuffer(GL_UNIFORM_BUFFER, ubos[b]);
    glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(blocks[b].second.size() * sizeof(float)),
                 blocks[b].second.data(), GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, static_cast<GLuint>(b), ubos[b]);
  }
  glViewport(0, 0, w, h);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> out(static_cast<std::size_t>(4 * w * h));
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, out.data());
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw std::runtime_error("GL error " + std::to_string(err));
  out.resize(static_cast<std::size_t>(4 * n));
  return out;
}

}  // namespace brdfkit::glsl
