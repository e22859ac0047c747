#pragma once
// The OpenGL entry points the renderer uses, resolved at run time through a getProcAddress
// callback (QOpenGLContext::getProcAddress in the Qt view, OSMesaGetProcAddress off screen), so
// that nothing links libGL and the GL of one context is never called through another library's
// symbols. <GL/gl.h> and <GL/glext.h> (libgl-dev) give the types and constants only: the
// function types come from decltype of their declarations (never called) and the PFN typedefs.
// Internal to engine/render (and the OSMesa library); the GUI includes gl_renderer.hpp only.
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>

#include "engine/render/gl_renderer.hpp"

namespace camber::render {

// X(type, Name) for gl<Name>.
#define CAMBER_GL_FUNCTIONS(X)                                             \
  X(decltype(&::glClear), Clear)                                           \
  X(decltype(&::glClearColor), ClearColor)                                 \
  X(decltype(&::glClearDepth), ClearDepth)                                 \
  X(decltype(&::glClearStencil), ClearStencil)                             \
  X(decltype(&::glEnable), Enable)                                         \
  X(decltype(&::glDisable), Disable)                                       \
  X(decltype(&::glViewport), Viewport)                                     \
  X(decltype(&::glDepthFunc), DepthFunc)                                   \
  X(decltype(&::glDepthMask), DepthMask)                                   \
  X(decltype(&::glColorMask), ColorMask)                                   \
  X(decltype(&::glBlendFunc), BlendFunc)                                   \
  X(decltype(&::glCullFace), CullFace)                                     \
  X(decltype(&::glFrontFace), FrontFace)                                   \
  X(decltype(&::glPolygonOffset), PolygonOffset)                           \
  X(decltype(&::glStencilFunc), StencilFunc)                               \
  X(decltype(&::glStencilOp), StencilOp)                                   \
  X(decltype(&::glStencilMask), StencilMask)                               \
  X(decltype(&::glDrawArrays), DrawArrays)                                 \
  X(decltype(&::glDrawElements), DrawElements)                             \
  X(decltype(&::glGetError), GetError)                                     \
  X(decltype(&::glGetString), GetString)                                   \
  X(decltype(&::glGetIntegerv), GetIntegerv)                               \
  X(decltype(&::glFinish), Finish)                                         \
  X(decltype(&::glFlush), Flush)                                           \
  X(decltype(&::glReadPixels), ReadPixels)                                 \
  X(decltype(&::glPixelStorei), PixelStorei)                               \
  X(PFNGLCREATESHADERPROC, CreateShader)                                   \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                   \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                 \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                     \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                           \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                   \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                 \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                   \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                     \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                   \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                         \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                 \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                       \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                       \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                         \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                         \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                         \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                         \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                         \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                           \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                           \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                       \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                       \
  X(PFNGLBUFFERDATAPROC, BufferData)                                       \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                 \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                             \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                             \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                       \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)             \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                     \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                         \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                             \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                             \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                       \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)             \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)               \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                           \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                           \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                     \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

struct GlApi {
#define CAMBER_GL_DECLARE(type, name) type name = nullptr;
  CAMBER_GL_FUNCTIONS(CAMBER_GL_DECLARE)
#undef CAMBER_GL_DECLARE
  // Resolves every entry point with `proc`; returns the names ("glClear", ...) it did not find.
  std::vector<std::string> load(GetProcAddress proc);
};

// "0x0502 (GL_INVALID_OPERATION)".
std::string glErrorName(GLenum e);

}  // namespace camber::render
