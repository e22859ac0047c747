#pragma once
// OpenGL 3.3 core renderer of the 3D scene (scene.hpp), shared by the Qt 3D view
// (gui/view3d, a QOpenGLWidget) and `camber render` (OSMesa, engine/render/offscreen). It draws
// into whatever framebuffer is bound when render() is called (the widget's FBO, an MSAA FBO, the
// OSMesa buffer), with VAOs/VBOs and GLSL 330 shaders: Blinn-Phong lighting (a directional key
// light fixed in the world, a weaker light from the eye, ambient), fog into the sky colour,
// translucent bodywork, planar shadows of the bodies on the road, the ground grid, tire force
// arrows. Works in a 3.3+ core or a compatibility context; multisampling is up to the
// framebuffer. Every GL entry point comes from the getProcAddress callback given to
// initialize(): nothing here links libGL.
//
// All calls need the context current on the calling thread; one renderer per context.
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/render/camera.hpp"
#include "engine/render/scene.hpp"

namespace camber::render {

// A GL context or renderer failure: what failed and why (missing entry points, GL version,
// shader log, framebuffer status, GL error).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns the address of a GL function by name ("glClear"), or null.
using GetProcAddress = void* (*)(const char* name);

struct RenderOptions {
  bool forces = false;           // tire force arrows (needs a pose from a run)
  double force_scale = 0.0;      // arrows [m/N]; 0: the scene's (Scene::force_scale)
  double bodywork_opacity = 0.55;  // 1: opaque bodywork (hides what is inside)
  bool shadows = true;           // planar shadows on the road (vehicles)
  bool grid = true;
};

struct GlApi;

class GlRenderer {
 public:
  GlRenderer();
  ~GlRenderer();  // frees nothing on the GPU: call release() with the context current before
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Resolves the entry points, checks the context (OpenGL >= 3.3, not ES), compiles the shaders.
  // Throws RenderError with the reason; the renderer then stays uninitialised.
  void initialize(GetProcAddress proc);
  bool initialized() const;
  std::string version() const;   // GL_VERSION
  std::string rendererName() const;  // GL_RENDERER

  // Draws `scene` at `pose` seen by `camera` into the bound framebuffer, viewport width x height
  // pixels (the scene is uploaded on first use and again when its id changes). Throws
  // RenderError on a GL error.
  void render(const Scene& scene, const Pose& pose, const OrbitCamera& camera, int width, int height,
              const RenderOptions& options = {});
  // Frees the GPU objects (context current); initialize() may be called again afterwards.
  void release();

  const GlApi& api() const;  // the resolved entry points (engine/render/gl_api.hpp)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camber::render
