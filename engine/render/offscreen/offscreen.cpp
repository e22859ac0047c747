#include "engine/render/offscreen/offscreen.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>

#include "engine/render/gl_api.hpp"

namespace camber::render {

namespace {

// OSMesaGetProcAddress returns a function pointer type; the renderer takes void*.
void* osmesaProc(const char* name) {
  const OSMESAproc f = OSMesaGetProcAddress(name);
  void* p = nullptr;
  static_assert(sizeof f == sizeof p, "function and object pointers differ in size");
  std::memcpy(&p, &f, sizeof p);
  return p;
}

}  // namespace

struct OffscreenRenderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;  // the context's colour buffer (rows from the bottom)
  int width = 0, height = 0;
  GlRenderer renderer;
  int samples = 1, max_size = 0;
  GLuint fbo = 0, color = 0, depth = 0;
  int fbo_w = 0, fbo_h = 0;
  bool fbo_failed = false;

  void makeCurrent(int w, int h) {
    const size_t bytes = 4 * static_cast<size_t>(w) * static_cast<size_t>(h);
    if (buffer.size() != bytes) buffer.assign(bytes, 0);
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw RenderError("OSMesa could not make its context current on a " + std::to_string(w) + " x " + std::to_string(h) +
                        " buffer");
    width = w;
    height = h;
  }

  void freeFbo() {
    const GlApi& gl = renderer.api();
    if (fbo) gl.DeleteFramebuffers(1, &fbo);
    if (color) gl.DeleteRenderbuffers(1, &color);
    if (depth) gl.DeleteRenderbuffers(1, &depth);
    fbo = color = depth = 0;
    fbo_w = fbo_h = 0;
  }

  // A multisampled framebuffer of the frame's size; false when the driver refuses it (the frame
  // is then drawn without multisampling, straight into the OSMesa buffer).
  bool msaaFbo(int w, int h) {
    if (samples <= 1 || fbo_failed) return false;
    if (fbo && fbo_w == w && fbo_h == h) return true;
    freeFbo();
    const GlApi& gl = renderer.api();
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.GenRenderbuffers(1, &color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    gl.GenRenderbuffers(1, &depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    while (gl.GetError() != GL_NO_ERROR) {
    }
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      freeFbo();
      fbo_failed = true;
      return false;
    }
    fbo_w = w;
    fbo_h = h;
    return true;
  }
};

OffscreenRenderer::OffscreenRenderer(int samples) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  I.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!I.ctx)
    throw RenderError("OSMesa could not create an OpenGL 3.3 core context (libOSMesa " + std::to_string(OSMESA_MAJOR_VERSION) +
                      "." + std::to_string(OSMESA_MINOR_VERSION) +
                      "; with GALLIUM_DRIVER set, try llvmpipe or softpipe)");
  try {
    I.makeCurrent(16, 16);
    I.renderer.initialize(&osmesaProc);
    const GlApi& gl = I.renderer.api();
    GLint max_samples = 0, max_rb = 0, max_vp[2] = {0, 0};
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, max_vp);
    GLint osw = 0, osh = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &osw);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &osh);
    I.max_size = std::min({osw > 0 ? osw : 16384, osh > 0 ? osh : 16384, max_rb > 0 ? max_rb : 16384, max_vp[0] > 0 ? max_vp[0] : 16384,
                           max_vp[1] > 0 ? max_vp[1] : 16384});
    I.samples = samples <= 1 ? 1 : std::max(1, std::min(samples, static_cast<int>(max_samples)));
    while (gl.GetError() != GL_NO_ERROR) {
    }
  } catch (...) {
    OSMesaDestroyContext(I.ctx);
    I.ctx = nullptr;
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& I = *impl_;
  if (!I.ctx) return;
  if (OSMesaMakeCurrent(I.ctx, I.buffer.data(), GL_UNSIGNED_BYTE, I.width, I.height)) {
    I.freeFbo();
    I.renderer.release();
  }
  OSMesaDestroyContext(I.ctx);
}

int OffscreenRenderer::maxSize() const { return impl_->max_size; }
int OffscreenRenderer::samples() const { return impl_->fbo_failed ? 1 : impl_->samples; }

std::string OffscreenRenderer::description() const {
  return "OSMesa: OpenGL " + impl_->renderer.version() + ", " + impl_->renderer.rendererName() + ", " +
         (samples() > 1 ? std::to_string(samples()) + "x MSAA" : std::string("no multisampling"));
}

Image OffscreenRenderer::render(const Scene& scene, const Pose& pose, const OrbitCamera& camera, int width, int height,
                                const RenderOptions& options) {
  Impl& I = *impl_;
  if (width < 1 || height < 1 || width > I.max_size || height > I.max_size)
    throw RenderError("cannot render " + std::to_string(width) + " x " + std::to_string(height) +
                      " pixels off screen (1 to " + std::to_string(I.max_size) + " each way)");
  I.makeCurrent(width, height);
  const GlApi& gl = I.renderer.api();
  const bool msaa = I.msaaFbo(width, height);
  gl.BindFramebuffer(GL_FRAMEBUFFER, msaa ? I.fbo : 0);
  I.renderer.render(scene, pose, camera, width, height, options);
  if (msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, I.fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  gl.Finish();
  const GLenum e = gl.GetError();
  if (e != GL_NO_ERROR) throw RenderError("OpenGL error " + glErrorName(e) + " while rendering off screen");
  // OSMesa's buffer has its rows from the bottom (OSMESA_Y_UP): flip, and make it opaque.
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(I.buffer.size());
  const size_t row = 4 * static_cast<size_t>(width);
  for (int y = 0; y < height; ++y)
    std::memcpy(img.rgba.data() + row * static_cast<size_t>(y), I.buffer.data() + row * static_cast<size_t>(height - 1 - y), row);
  for (size_t k = 3; k < img.rgba.size(); k += 4) img.rgba[k] = 255;
  return img;
}

}  // namespace camber::render
