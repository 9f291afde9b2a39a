#include "brdfkit/gl/context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "brdfkit/gl/api.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define BRDFKIT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BRDFKIT_ASAN 1
#endif
#endif
#if defined(BRDFKIT_ASAN)
#include <link.h>
#endif

namespace brdfkit::gl {

namespace {
const GlApi* g_current = nullptr;
}
const GlApi& gl_api() {
  if (!g_current)
    throw std::logic_error("brdfkit: a GL call without a current brdfkit::gl::GlContext");
  return *g_current;
}

namespace {

// Fills the table; false (naming the first missing function) if one is missing.
template <class Get>
bool load_gl(GlApi& api, Get get, std::string* why) {
#define BRDFKIT_GL_LOAD(type, name)                              \
  api.fn_##name = reinterpret_cast<type>(get(#name));            \
  if (!api.fn_##name) {                                          \
    *why = std::string("the GL implementation has no ") + #name; \
    return false;                                                \
  }
  BRDFKIT_GL_FUNCTIONS(BRDFKIT_GL_LOAD)
#undef BRDFKIT_GL_LOAD
  return true;
}

// OSMesa, declared here (values from GL/osmesa.h) so that neither its header nor its library is
// needed to build: it is dlopen'ed when EGL fails.
using OSMesaContext = struct osmesa_context*;
using OSMesaCreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using OSMesaDestroyContextFn = void (*)(OSMesaContext);
using OSMesaMakeCurrentFn = unsigned char (*)(OSMesaContext, void*, unsigned, int, int);
using OSMesaGetProcAddressFn = void (*(*)(const char*))();
constexpr int kOsmesaFormat = 0x22, kOsmesaDepthBits = 0x30, kOsmesaStencilBits = 0x31,
              kOsmesaAccumBits = 0x32, kOsmesaProfile = 0x33, kOsmesaCoreProfile = 0x34,
              kOsmesaMajor = 0x36, kOsmesaMinor = 0x37;
constexpr unsigned kGlRgba = 0x1908, kGlUnsignedByte = 0x1401;

#if defined(BRDFKIT_ASAN)
// AddressSanitizer builds only: keeps the DRI driver that EGL loaded (Mesa's swrast_dri.so with
// llvmpipe) mapped until exit. eglTerminate dlcloses it, and blocks that only the driver's own
// static data still pointed to (a u_mm heap, two 56-byte blocks) then look leaked to
// LeakSanitizer at exit, attributed to no module or a wrong one (libasan.so, libubsan.so).
// Mapped, they stay reachable, and the driver is loaded once instead of once per context.
void keep_dri_drivers_loaded() {
  std::vector<std::string> drivers;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        if (name.size() > 7 && name.compare(name.size() - 7, 7, "_dri.so") == 0)
          static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &drivers);
  for (const std::string& d : drivers)  // a reference that is never closed: loaded until exit
    dlopen(d.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}
#endif

EGLDisplay open_display(std::string* why) {
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) {
    *why = "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)";
    return EGL_NO_DISPLAY;
  }
  // 1. Mesa's surfaceless platform
  EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  // 2. the device platform (the first device, software or GPU)
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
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
    throw std::runtime_error(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                             " shader: " + log);
  }
  return s;
}

}  // namespace

GlContext::GlContext() : gl_(std::make_unique<GlApi>()) {}

std::unique_ptr<GlContext> GlContext::create(Api api, std::string* why, Backend backend) {
  std::string reason;
  if (!why) why = &reason;
  if (backend == Backend::automatic) {
    if (const char* env = std::getenv("BRDFKIT_GL_BACKEND"); env && *env) {
      if (std::strcmp(env, "egl") == 0) {
        backend = Backend::egl;
      } else if (std::strcmp(env, "osmesa") == 0) {
        backend = Backend::osmesa;
      } else {
        *why = std::string("BRDFKIT_GL_BACKEND is \"") + env + "\"; expected egl or osmesa";
        return nullptr;
      }
    }
  }
  std::unique_ptr<GlContext> ctx(new GlContext);
  ctx->api_ = api;
  std::string egl_why, osmesa_why;
  if (backend != Backend::osmesa) {
    if (ctx->init_egl(api, &egl_why)) return ctx;
    if (backend == Backend::egl) {
      *why = "EGL: " + egl_why;
      return nullptr;
    }
  }
  if (api == Api::gl45_core && ctx->init_osmesa(&osmesa_why)) return ctx;
  if (api != Api::gl45_core) osmesa_why = "OSMesa offers desktop GL only, not GLES";
  *why = (backend == Backend::osmesa ? std::string() : "EGL: " + egl_why + "; ") +
         "OSMesa: " + osmesa_why;
  return nullptr;
}

bool GlContext::init_egl(Api api, std::string* why) {
  EGLDisplay d = open_display(why);
  if (d == EGL_NO_DISPLAY) return false;
  if (!eglBindAPI(api == Api::gles32 ? EGL_OPENGL_ES_API : EGL_OPENGL_API)) {
    *why = "eglBindAPI failed";
    eglTerminate(d);
    return false;
  }
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE,
                                   api == Api::gles32 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, config_attribs, &config, 1, &n) || n < 1) {
    // surfaceless contexts do not need a pbuffer-capable config
    const EGLint any[] = {EGL_RENDERABLE_TYPE,
                          api == Api::gles32 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(d, any, &config, 1, &n) || n < 1) {
      *why = "no EGL config for the requested API";
      eglTerminate(d);
      return false;
    }
  }
  const EGLint gl_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  const EGLint es_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
                               EGL_NONE};
  EGLContext c =
      eglCreateContext(d, config, EGL_NO_CONTEXT, api == Api::gles32 ? es_attribs : gl_attribs);
  if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    *why = "eglCreateContext/eglMakeCurrent failed for " +
           std::string(api == Api::gles32 ? "GLES 3.2" : "GL 4.5 core");
    if (c != EGL_NO_CONTEXT) eglDestroyContext(d, c);
    eglTerminate(d);
    return false;
  }
  display_ = d;
  context_ = c;
  backend_ = Backend::egl;
#if defined(BRDFKIT_ASAN)
  keep_dri_drivers_loaded();
#endif
  if (!load_gl(
          *gl_, [](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); },
          why)) {
    eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(d, c);
    eglTerminate(d);
    display_ = context_ = nullptr;
    return false;
  }
  g_current = gl_.get();
  return true;
}

bool GlContext::init_osmesa(std::string* why) {
  void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
  if (!lib) lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    *why = "libOSMesa.so.8 not found (Debian: libosmesa6)";
    return false;
  }
  osmesa_ = lib;
  const auto create =
      reinterpret_cast<OSMesaCreateContextAttribsFn>(dlsym(lib, "OSMesaCreateContextAttribs"));
  const auto make_current = reinterpret_cast<OSMesaMakeCurrentFn>(dlsym(lib, "OSMesaMakeCurrent"));
  const auto get_proc =
      reinterpret_cast<OSMesaGetProcAddressFn>(dlsym(lib, "OSMesaGetProcAddress"));
  if (!create || !make_current || !get_proc) {
    *why = "libOSMesa lacks OSMesaCreateContextAttribs/MakeCurrent/GetProcAddress";
    return false;
  }
  const int attribs[] = {kOsmesaFormat,
                         static_cast<int>(kGlRgba),
                         kOsmesaDepthBits,
                         24,
                         kOsmesaStencilBits,
                         0,
                         kOsmesaAccumBits,
                         0,
                         kOsmesaProfile,
                         kOsmesaCoreProfile,
                         kOsmesaMajor,
                         4,
                         kOsmesaMinor,
                         5,
                         0};
  OSMesaContext c = create(attribs, nullptr);
  if (!c) {
    *why = "OSMesaCreateContextAttribs failed for GL 4.5 core";
    return false;
  }
  const auto destroy = reinterpret_cast<OSMesaDestroyContextFn>(dlsym(lib, "OSMesaDestroyContext"));
  buffer_.assign(4 * 4 * 4, 0);  // rendering goes to brdfkit's own framebuffers
  if (!make_current(c, buffer_.data(), kGlUnsignedByte, 4, 4) ||
      !load_gl(
          *gl_, [get_proc](const char* name) { return reinterpret_cast<void*>(get_proc(name)); },
          why)) {
    if (why->empty()) *why = "OSMesaMakeCurrent failed";
    if (destroy) destroy(c);
    return false;
  }
  context_ = c;
  backend_ = Backend::osmesa;
  g_current = gl_.get();
  return true;
}

GlContext::~GlContext() {
  if (g_current == gl_.get()) g_current = nullptr;
  if (backend_ == Backend::egl && display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  if (backend_ == Backend::osmesa && context_ && osmesa_) {
    const auto destroy =
        reinterpret_cast<OSMesaDestroyContextFn>(dlsym(osmesa_, "OSMesaDestroyContext"));
    if (destroy) destroy(static_cast<OSMesaContext>(context_));
  }
  // libOSMesa stays loaded: unloading a GL driver while the process runs is not safe
}

std::string GlContext::renderer() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", " + (v ? v : "?") +
         (backend_ == Backend::osmesa ? " (OSMesa)" : " (EGL)");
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

namespace {

// The uniform blocks' data into buffers of their own (ubos), bound at each block's binding (its
// index in `blocks` where it names none).
void bind_blocks(GLuint prog, const std::vector<UniformBlock>& blocks, std::vector<GLuint>& ubos) {
  ubos.resize(blocks.size());
  if (!blocks.empty()) glGenBuffers(static_cast<GLsizei>(ubos.size()), ubos.data());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const GLuint idx = glGetUniformBlockIndex(prog, blocks[b].name.c_str());
    if (idx == GL_INVALID_INDEX) throw std::runtime_error("no uniform block " + blocks[b].name);
    GLuint binding = static_cast<GLuint>(b);
    if (blocks[b].binding < 0)
      glUniformBlockBinding(prog, idx, binding);
    else
      binding = static_cast<GLuint>(blocks[b].binding);
    glBindBuffer(GL_UNIFORM_BUFFER, ubos[b]);
    glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(blocks[b].data.size() * sizeof(float)),
                 blocks[b].data.data(), GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, binding, ubos[b]);
  }
}

// Each plain uniform, 1 to 4 floats.
void set_uniforms(GLuint prog, const std::vector<Uniform>& uniforms) {
  for (const Uniform& u : uniforms) {
    const GLint loc = glGetUniformLocation(prog, u.name.c_str());
    if (loc < 0) throw std::runtime_error("no uniform " + u.name);
    const std::vector<float>& v = u.value;
    switch (v.size()) {
      case 1:
        glUniform1f(loc, v[0]);
        break;
      case 2:
        glUniform2f(loc, v[0], v[1]);
        break;
      case 3:
        glUniform3f(loc, v[0], v[1], v[2]);
        break;
      case 4:
        glUniform4f(loc, v[0], v[1], v[2], v[3]);
        break;
      default:
        throw std::runtime_error("uniform " + u.name + ": 1 to 4 values, got " +
                                 std::to_string(v.size()));
    }
  }
}

}  // namespace

std::vector<float> evaluate_pairs(const std::string& version_line, const std::string& library,
                                  const std::string& expression, const std::vector<Pair>& pairs,
                                  const std::vector<UniformBlock>& blocks,
                                  const std::vector<Uniform>& uniforms) {
  const int n = static_cast<int>(pairs.size());
  if (n == 0) return {};
  const int w = std::min(n, 256), h = (n + w - 1) / w;
  const bool es = version_line.find(" es") != std::string::npos;
  const std::string precision =
      es ? "precision highp float;\nprecision highp int;\nprecision highp sampler2D;\n" : "";
  const std::string vs = version_line + "\n" + precision +
                         "void main() {\n  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, "
                         "float((gl_VertexID & 2) << 1) - 1.0);\n"
                         "  gl_Position = vec4(p, 0.0, 1.0);\n}\n";
  const std::string fs =
      version_line + "\n" + precision + library +
      "\nuniform sampler2D bk_wi_tex;\nuniform sampler2D bk_wo_tex;\nout vec4 bk_out;\n"
      "void main() {\n  ivec2 p = ivec2(gl_FragCoord.xy);\n"
      "  vec3 wi = texelFetch(bk_wi_tex, p, 0).xyz;\n  vec3 wo = texelFetch(bk_wo_tex, p, 0).xyz;\n"
      "  bk_out = " +
      expression + ";\n}\n";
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
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT,
                 t < 2 ? src[t] : nullptr);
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
  bind_blocks(prog, blocks, o.ubos);
  set_uniforms(prog, uniforms);
  glViewport(0, 0, w, h);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> out(static_cast<std::size_t>(4 * w * h));
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, out.data());
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw std::runtime_error("GL error " + std::to_string(err));
  out.resize(static_cast<std::size_t>(4 * n));
  return out;
}

}  // namespace brdfkit::gl
