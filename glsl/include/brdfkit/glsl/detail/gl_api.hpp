// The OpenGL entry points brdfkit uses, loaded at run time from the current context's
// implementation (eglGetProcAddress, or OSMesaGetProcAddress for the OSMesa fallback), so the
// library links no GL implementation and can fall back from EGL to OSMesa at run time.
// Internal: include it instead of a GL header in code that calls GL.
#pragma once

#include <GL/glcorearb.h>  // types and PFN...PROC typedefs only (no GL_GLEXT_PROTOTYPES)

#define BRDFKIT_GL_FUNCTIONS(X)                                  \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                     \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                       \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                           \
  X(PFNGLBINDBUFFERBASEPROC, glBindBufferBase)                   \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                 \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)               \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                         \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                 \
  X(PFNGLBUFFERDATAPROC, glBufferData)                           \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)   \
  X(PFNGLCLEARPROC, glClear)                                     \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)                     \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                     \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                     \
  X(PFNGLCREATESHADERPROC, glCreateShader)                       \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                     \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)           \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                     \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)         \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                       \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)           \
  X(PFNGLDEPTHFUNCPROC, glDepthFunc)                             \
  X(PFNGLDISABLEPROC, glDisable)                                 \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                           \
  X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                         \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)                       \
  X(PFNGLENABLEPROC, glEnable)                                   \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) \
  X(PFNGLFINISHPROC, glFinish)                                   \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer) \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)       \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                           \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                 \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)               \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                         \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                 \
  X(PFNGLGETERRORPROC, glGetError)                               \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)             \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                       \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)               \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                         \
  X(PFNGLGETSTRINGPROC, glGetString)                             \
  X(PFNGLGETUNIFORMBLOCKINDEXPROC, glGetUniformBlockIndex)       \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)           \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                         \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                         \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                           \
  X(PFNGLREADPIXELSPROC, glReadPixels)                           \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)         \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                       \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                           \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                     \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                             \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                             \
  X(PFNGLUNIFORM2FPROC, glUniform2f)                             \
  X(PFNGLUNIFORM3FPROC, glUniform3f)                             \
  X(PFNGLUNIFORM4FPROC, glUniform4f)                             \
  X(PFNGLUNIFORM4FVPROC, glUniform4fv)                           \
  X(PFNGLUNIFORMBLOCKBINDINGPROC, glUniformBlockBinding)         \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)               \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)         \
  X(PFNGLVIEWPORTPROC, glViewport)

namespace brdfkit::glsl::detail {

struct GlApi {
#define BRDFKIT_GL_DECLARE(type, name) type fn_##name = nullptr;
  BRDFKIT_GL_FUNCTIONS(BRDFKIT_GL_DECLARE)
#undef BRDFKIT_GL_DECLARE
};

/// The table of the current brdfkit GlContext; throws std::logic_error when none is current.
const GlApi& gl_api();

}  // namespace brdfkit::glsl::detail

// Every call site's glFoo(...) goes through the table. (The X-macro above names the members
// fn_glFoo with ##, so these definitions never expand inside it.)
#define glActiveTexture (::brdfkit::glsl::detail::gl_api().fn_glActiveTexture)
#define glAttachShader (::brdfkit::glsl::detail::gl_api().fn_glAttachShader)
#define glBindBuffer (::brdfkit::glsl::detail::gl_api().fn_glBindBuffer)
#define glBindBufferBase (::brdfkit::glsl::detail::gl_api().fn_glBindBufferBase)
#define glBindFramebuffer (::brdfkit::glsl::detail::gl_api().fn_glBindFramebuffer)
#define glBindRenderbuffer (::brdfkit::glsl::detail::gl_api().fn_glBindRenderbuffer)
#define glBindTexture (::brdfkit::glsl::detail::gl_api().fn_glBindTexture)
#define glBindVertexArray (::brdfkit::glsl::detail::gl_api().fn_glBindVertexArray)
#define glBufferData (::brdfkit::glsl::detail::gl_api().fn_glBufferData)
#define glCheckFramebufferStatus (::brdfkit::glsl::detail::gl_api().fn_glCheckFramebufferStatus)
#define glClear (::brdfkit::glsl::detail::gl_api().fn_glClear)
#define glClearBufferfv (::brdfkit::glsl::detail::gl_api().fn_glClearBufferfv)
#define glCompileShader (::brdfkit::glsl::detail::gl_api().fn_glCompileShader)
#define glCreateProgram (::brdfkit::glsl::detail::gl_api().fn_glCreateProgram)
#define glCreateShader (::brdfkit::glsl::detail::gl_api().fn_glCreateShader)
#define glDeleteBuffers (::brdfkit::glsl::detail::gl_api().fn_glDeleteBuffers)
#define glDeleteFramebuffers (::brdfkit::glsl::detail::gl_api().fn_glDeleteFramebuffers)
#define glDeleteProgram (::brdfkit::glsl::detail::gl_api().fn_glDeleteProgram)
#define glDeleteRenderbuffers (::brdfkit::glsl::detail::gl_api().fn_glDeleteRenderbuffers)
#define glDeleteShader (::brdfkit::glsl::detail::gl_api().fn_glDeleteShader)
#define glDeleteTextures (::brdfkit::glsl::detail::gl_api().fn_glDeleteTextures)
#define glDeleteVertexArrays (::brdfkit::glsl::detail::gl_api().fn_glDeleteVertexArrays)
#define glDepthFunc (::brdfkit::glsl::detail::gl_api().fn_glDepthFunc)
#define glDisable (::brdfkit::glsl::detail::gl_api().fn_glDisable)
#define glDrawArrays (::brdfkit::glsl::detail::gl_api().fn_glDrawArrays)
#define glDrawBuffers (::brdfkit::glsl::detail::gl_api().fn_glDrawBuffers)
#define glDrawElements (::brdfkit::glsl::detail::gl_api().fn_glDrawElements)
#define glEnable (::brdfkit::glsl::detail::gl_api().fn_glEnable)
#define glEnableVertexAttribArray (::brdfkit::glsl::detail::gl_api().fn_glEnableVertexAttribArray)
#define glFinish (::brdfkit::glsl::detail::gl_api().fn_glFinish)
#define glFramebufferRenderbuffer (::brdfkit::glsl::detail::gl_api().fn_glFramebufferRenderbuffer)
#define glFramebufferTexture2D (::brdfkit::glsl::detail::gl_api().fn_glFramebufferTexture2D)
#define glGenBuffers (::brdfkit::glsl::detail::gl_api().fn_glGenBuffers)
#define glGenFramebuffers (::brdfkit::glsl::detail::gl_api().fn_glGenFramebuffers)
#define glGenRenderbuffers (::brdfkit::glsl::detail::gl_api().fn_glGenRenderbuffers)
#define glGenTextures (::brdfkit::glsl::detail::gl_api().fn_glGenTextures)
#define glGenVertexArrays (::brdfkit::glsl::detail::gl_api().fn_glGenVertexArrays)
#define glGetError (::brdfkit::glsl::detail::gl_api().fn_glGetError)
#define glGetProgramInfoLog (::brdfkit::glsl::detail::gl_api().fn_glGetProgramInfoLog)
#define glGetProgramiv (::brdfkit::glsl::detail::gl_api().fn_glGetProgramiv)
#define glGetShaderInfoLog (::brdfkit::glsl::detail::gl_api().fn_glGetShaderInfoLog)
#define glGetShaderiv (::brdfkit::glsl::detail::gl_api().fn_glGetShaderiv)
#define glGetString (::brdfkit::glsl::detail::gl_api().fn_glGetString)
#define glGetUniformBlockIndex (::brdfkit::glsl::detail::gl_api().fn_glGetUniformBlockIndex)
#define glGetUniformLocation (::brdfkit::glsl::detail::gl_api().fn_glGetUniformLocation)
#define glLinkProgram (::brdfkit::glsl::detail::gl_api().fn_glLinkProgram)
#define glPixelStorei (::brdfkit::glsl::detail::gl_api().fn_glPixelStorei)
#define glReadBuffer (::brdfkit::glsl::detail::gl_api().fn_glReadBuffer)
#define glReadPixels (::brdfkit::glsl::detail::gl_api().fn_glReadPixels)
#define glRenderbufferStorage (::brdfkit::glsl::detail::gl_api().fn_glRenderbufferStorage)
#define glShaderSource (::brdfkit::glsl::detail::gl_api().fn_glShaderSource)
#define glTexImage2D (::brdfkit::glsl::detail::gl_api().fn_glTexImage2D)
#define glTexParameteri (::brdfkit::glsl::detail::gl_api().fn_glTexParameteri)
#define glUniform1f (::brdfkit::glsl::detail::gl_api().fn_glUniform1f)
#define glUniform1i (::brdfkit::glsl::detail::gl_api().fn_glUniform1i)
#define glUniform2f (::brdfkit::glsl::detail::gl_api().fn_glUniform2f)
#define glUniform3f (::brdfkit::glsl::detail::gl_api().fn_glUniform3f)
#define glUniform4f (::brdfkit::glsl::detail::gl_api().fn_glUniform4f)
#define glUniform4fv (::brdfkit::glsl::detail::gl_api().fn_glUniform4fv)
#define glUniformBlockBinding (::brdfkit::glsl::detail::gl_api().fn_glUniformBlockBinding)
#define glUniformMatrix4fv (::brdfkit::glsl::detail::gl_api().fn_glUniformMatrix4fv)
#define glUseProgram (::brdfkit::glsl::detail::gl_api().fn_glUseProgram)
#define glVertexAttribPointer (::brdfkit::glsl::detail::gl_api().fn_glVertexAttribPointer)
#define glViewport (::brdfkit::glsl::detail::gl_api().fn_glViewport)
