#pragma once
// The 3D scene rendered off screen, with no display: Mesa's OSMesa (libOSMesa, llvmpipe on the
// CPU) gives an OpenGL 3.3 core context drawing into memory, the engine's GlRenderer draws the
// scene into a multisampled framebuffer there, and the frame comes back as RGBA pixels; PNG files
// are written with libpng. Library camber_offscreen (Camber::offscreen): the only code that links
// OSMesa, so camber_engine stays free of any GL library.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/render/gl_renderer.hpp"

namespace camber::render {

// 8-bit RGBA pixels, rows from the top of the image.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  const std::uint8_t* pixel(int x, int y) const { return rgba.data() + 4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)); }
};

class OffscreenRenderer {
 public:
  // An OSMesa OpenGL 3.3 core context and the renderer in it; `samples` is the multisampling
  // (clamped to what the driver allows; <= 1: none). Throws RenderError when OSMesa cannot
  // create the context or the renderer cannot initialise (with the reason).
  explicit OffscreenRenderer(int samples = 4);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // One frame, width x height pixels (1 .. maxSize()). Throws RenderError.
  Image render(const Scene& scene, const Pose& pose, const OrbitCamera& camera, int width, int height,
               const RenderOptions& options = {});
  int maxSize() const;     // the largest width or height the context renders
  int samples() const;     // multisampling in use (1: none)
  std::string description() const;  // "OSMesa: OpenGL 4.5 (Core Profile) Mesa ..., llvmpipe ..., 4x MSAA"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNG (8-bit RGB; the image is opaque) written atomically through engine/io/atomic_file.hpp:
// InputError naming the path when it cannot be encoded or written.
void writePng(const std::string& path, const Image& image);
std::vector<std::uint8_t> encodePng(const Image& image);
// Decodes a PNG file into RGBA. Throws InputError naming the path.
Image readPng(const std::string& path);

}  // namespace camber::render
