// The OpenGL 3.3 core functions the renderer uses, resolved at run time through
// eglGetProcAddress so no GL or EGL library is a link-time dependency.
#pragma once

#include <GL/glcorearb.h>

#define GAMBENCH_GL_FUNCTIONS(X)                                     \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                     \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                     \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)               \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                   \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                   \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)             \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)             \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)     \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)       \
  X(PFNGLVIEWPORTPROC, glViewport)                                   \
  X(PFNGLCLEARCOLORPROC, glClearColor)                               \
  X(PFNGLCLEARPROC, glClear)                                         \
  X(PFNGLENABLEPROC, glEnable)                                       \
  X(PFNGLCREATESHADERPROC, glCreateShader)                           \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                           \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                         \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                             \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                   \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                           \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                         \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                           \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                             \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                           \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                 \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                               \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                         \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)               \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                   \
  X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv)                   \
  X(PFNGLUNIFORM3FVPROC, glUniform3fv)                               \
  X(PFNGLUNIFORM4FVPROC, glUniform4fv)                               \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                                 \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                     \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                     \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)               \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                               \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                               \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                         \
  X(PFNGLBUFFERDATAPROC, glBufferData)                               \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)             \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)     \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                               \
  X(PFNGLREADPIXELSPROC, glReadPixels)                               \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                             \
  X(PFNGLGETSTRINGPROC, glGetString)                                 \
  X(PFNGLGETERRORPROC, glGetError)                                   \
  X(PFNGLFINISHPROC, glFinish)

namespace gambench::sim::gl {

struct Api {
#define GAMBENCH_GL_DECLARE(type, name) type name = nullptr;
  GAMBENCH_GL_FUNCTIONS(GAMBENCH_GL_DECLARE)
#undef GAMBENCH_GL_DECLARE
};

}  // namespace gambench::sim::gl
