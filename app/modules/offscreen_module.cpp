// libcamber-offscreen.so: the off-screen renderer (OSMesa) as a module of the camber executable
// (app/modules.hpp).
#include "app/modules.hpp"
#include "engine/render/offscreen/offscreen.hpp"

namespace camber::app {
namespace {

class Context final : public OffscreenContext {
 public:
  explicit Context(int samples) : r_(samples) {}
  render::Image render(const render::Scene& scene, const render::Pose& pose, const render::OrbitCamera& camera, int width,
                       int height, const render::RenderOptions& options) override {
    return r_.render(scene, pose, camera, width, height, options);
  }
  void writePng(const std::string& path, const render::Image& image) const override { render::writePng(path, image); }
  std::string description() const override { return r_.description(); }

 private:
  render::OffscreenRenderer r_;
};

class Module final : public OffscreenModule {
 public:
  std::unique_ptr<OffscreenContext> open(int samples) const override { return std::make_unique<Context>(samples); }
};

}  // namespace
}  // namespace camber::app

extern "C" __attribute__((visibility("default"))) const void* camber_offscreen_module() {
  static const camber::app::Module m;
  return static_cast<const camber::app::OffscreenModule*>(&m);
}
