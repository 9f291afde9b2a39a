// The OpenGL entry points brdfkit uses, loaded at run time from the current context's
// implementation (eglGetProcAddress, or OSMesaGetProcAddress for the OSMesa fallback), so the
// library links no GL implementation and can fall back from EGL to OSMesa at run time.
// Include it instead of a GL header in code that calls GL (brdfkit::gl, public).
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

namespace brdfkit::gl {

struct GlApi {
#define BRDFKIT_GL_DECLARE(type, name) type fn_##name = nullptr;
  BRDFKIT_GL_FUNCTIONS(BRDFKIT_GL_DECLARE)
#undef BRDFKIT_GL_DECLARE
};

/// The table of the current brdfkit GlContext; throws std::logic_error when none is current.
const GlApi& gl_api();

}  // namespace brdfkit::gl

// Every call site's glFoo(...) goes through the table. (The X-macro above names the members
// fn_glFoo with ##, so these definitions never expand inside it.)
#define glActiveTexture (::brdfkit::gl::gl_api().fn_glActiveTexture)
#define glAttachShader (::brdfkit::gl::gl_api().fn_glAttachShader)
#define glBindBuffer (::brdfkit::gl::gl_api().fn_glBindBuffer)
#define glBindBufferBase (::brdfkit::gl::gl_api().fn_glBindBufferBase)
#define glBindFramebuffer (::brdfkit::gl::gl_api().fn_glBindFramebuffer)
#define glBindRenderbuffer (::brdfkit::gl::gl_api().fn_glBindRenderbuffer)
#define glBindTexture (::brdfkit::gl::gl_api().fn_glBindTexture)
#define glBindVertexArray (::brdfkit::gl::gl_api().fn_glBindVertexArray)
#define glBufferData (::brdfkit::gl::gl_api().fn_glBufferData)
#define glCheckFramebufferStatus (::brdfkit::gl::gl_api().fn_glCheckFramebufferStatus)
#define glClear (::brdfkit::gl::gl_api().fn_glClear)
#define glClearBufferfv (::brdfkit::gl::gl_api().fn_glClearBufferfv)
#define glCompileShader (::brdfkit::gl::gl_api().fn_glCompileShader)
#define glCreateProgram (::brdfkit::gl::gl_api().fn_glCreateProgram)
#define glCreateShader (::brdfkit::gl::gl_api().fn_glCreateShader)
#define glDeleteBuffers (::brdfkit::gl::gl_api().fn_glDeleteBuffers)
#define glDeleteFramebuffers (::brdfkit::gl::gl_api().fn_glDeleteFramebuffers)
#define glDeleteProgram (::brdfkit::gl::gl_api().fn_glDeleteProgram)
#define glDeleteRenderbuffers (::brdfkit::gl::gl_api().fn_glDeleteRenderbuffers)
#define glDeleteShader (::brdfkit::gl::gl_api().fn_glDeleteShader)
#define glDeleteTextures (::brdfkit::gl::gl_api().fn_glDeleteTextures)
#define glDeleteVertexArrays (::brdfkit::gl::gl_api().fn_glDeleteVertexArrays)
#define glDepthFunc (::brdfkit::gl::gl_api().fn_glDepthFunc)
#define glDisable (::brdfkit::gl::gl_api().fn_glDisable)
#define glDrawArrays (::brdfkit::gl::gl_api().fn_glDrawArrays)
#define glDrawBuffers (::brdfkit::gl::gl_api().fn_glDrawBuffers)
#define glDrawElements (::brdfkit::gl::gl_api().fn_glDrawElements)
#define glEnable (::brdfkit::gl::gl_api().fn_glEnable)
#define glEnableVertexAttribArray (::brdfkit::gl::gl_api().fn_glEnableVertexAttribArray)
#define glFinish (::brdfkit::gl::gl_api().fn_glFinish)
#define glFramebufferRenderbuffer (::brdfkit::gl::gl_api().fn_glFramebufferRenderbuffer)
#define glFramebufferTexture2D (::brdfkit::gl::gl_api().fn_glFramebufferTexture2D)
#define glGenBuffers (::brdfkit::gl::gl_api().fn_glGenBuffers)
#define glGenFramebuffers (::brdfkit::gl::gl_api().fn_glGenFramebuffers)
#define glGenRenderbuffers (::brdfkit::gl::gl_api().fn_glGenRenderbuffers)
#define glGenTextures (::brdfkit::gl::gl_api().fn_glGenTextures)
#define glGenVertexArrays (::brdfkit::gl::gl_api().fn_glGenVertexArrays)
#define glGetError (::brdfkit::gl::gl_api().fn_glGetError)
#define glGetProgramInfoLog (::brdfkit::gl::gl_api().fn_glGetProgramInfoLog)
#define glGetProgramiv (::brdfkit::gl::gl_api().fn_glGetProgramiv)
#define glGetShaderInfoLog (::brdfkit::gl::gl_api().fn_glGetShaderInfoLog)
#define glGetShaderiv (::brdfkit::gl::gl_api().fn_glGetShaderiv)
#define glGetString (::brdfkit::gl::gl_api().fn_glGetString)
#define glGetUniformBlockIndex (::brdfkit::gl::gl_api().fn_glGetUniformBlockIndex)
#define glGetUniformLocation (::brdfkit::gl::gl_api().fn_glGetUniformLocation)
#define glLinkProgram (::brdfkit::gl::gl_api().fn_glLinkProgram)
#define glPixelStorei (::brdfkit::gl::gl_api().fn_glPixelStorei)
#define glReadBuffer (::brdfkit::gl::gl_api().fn_glReadBuffer)
#define glReadPixels (::brdfkit::gl::gl_api().fn_glReadPixels)
#define glRenderbufferStorage (::brdfkit::gl::gl_api().fn_glRenderbufferStorage)
#define glShaderSource (::brdfkit::gl::gl_api().fn_glShaderSource)
#define glTexImage2D (::brdfkit::gl::gl_api().fn_glTexImage2D)
#define glTexParameteri (::brdfkit::gl::gl_api().fn_glTexParameteri)
#define glUniform1f (::brdfkit::gl::gl_api().fn_glUniform1f)
#define glUniform1i (::brdfkit::gl::gl_api().fn_glUniform1i)
#define glUniform2f (::brdfkit::gl::gl_api().fn_glUniform2f)
#define glUniform3f (::brdfkit::gl::gl_api().fn_glUniform3f)
#define glUniform4f (::brdfkit::gl::gl_api().fn_glUniform4f)
#define glUniform4fv (::brdfkit::gl::gl_api().fn_glUniform4fv)
#define glUniformBlockBinding (::brdfkit::gl::gl_api().fn_glUniformBlockBinding)
#define glUniformMatrix4fv (::brdfkit::gl::gl_api().fn_glUniformMatrix4fv)
#define glUseProgram (::brdfkit::gl::gl_api().fn_glUseProgram)
#define glVertexAttribPointer (::brdfkit::gl::gl_api().fn_glVertexAttribPointer)
#define glViewport (::brdfkit::gl::gl_api().fn_glViewport)
