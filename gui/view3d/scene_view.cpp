// SceneView: the engine's scene (engine/render/scene.hpp) drawn by the engine's GlRenderer in a
// QOpenGLWidget. The renderer's GL entry points come from QOpenGLContext::getProcAddress of the
// context current at initialisation; the widget's context, or, when the widget has none yet
// (hidden, never shown), a context of our own on a QOffscreenSurface for renderImage().
#include "gui/view3d/scene_view.hpp"

#include <QGuiApplication>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QSaveFile>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <cmath>
#include <cstring>
#include <optional>

#include "engine/core/errors.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/gl_renderer.hpp"
#include "engine/render/scene.hpp"

namespace camber::view3d {

namespace {

// The renderer's callback: the current Qt context's getProcAddress, as void*.
void* qtProcAddress(const char* name) {
  QOpenGLContext* c = QOpenGLContext::currentContext();
  if (!c) return nullptr;
  const QFunctionPointer f = c->getProcAddress(name);
  void* p = nullptr;
  static_assert(sizeof f == sizeof p, "function and object pointers differ in size");
  std::memcpy(&p, &f, sizeof p);
  return p;
}

QSurfaceFormat viewFormat() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  f.setStencilBufferSize(8);
  f.setSamples(4);
  return f;
}

}  // namespace

struct SceneView::Impl {
  std::shared_ptr<const session::ManeuverRun> run;
  std::optional<render::Scene> scene;
  std::optional<render::PoseSampler> sampler;
  render::Scene empty;  // drawn without a model: the sky
  render::Pose pose;
  double t = 0.0;
  bool forces = false;
  render::CameraPreset preset = render::CameraPreset::Chase;
  render::OrbitCamera camera;
  bool framed = false;  // camera set for the current scene (else framed at the next paint)
  bool adjusted = false;  // the mouse moved the camera since the preset: follow, do not re-frame
  QString model_note;   // why the model is shown at its reference configuration

  // The widget's context
  render::GlRenderer renderer;
  enum class Gl { Unknown, Ok, Failed } gl = Gl::Unknown;
  QString gl_error;
  // Our own context for renderImage() when the widget has none
  std::unique_ptr<QOpenGLContext> own;
  std::unique_ptr<QOffscreenSurface> own_surface;
  render::GlRenderer own_renderer;
  bool own_failed = false;

  QPoint last;
  enum class Drag { None, Orbit, Pan } drag = Drag::None;

  const render::Scene& current() const { return scene ? *scene : empty; }
  double aspect(QSize s) const { return s.height() > 0 ? static_cast<double>(s.width()) / s.height() : 1.0; }
};

SceneView::SceneView(QWidget* parent) : QOpenGLWidget(parent), d_(std::make_unique<Impl>()) {
  setFormat(viewFormat());
  setFocusPolicy(Qt::StrongFocus);
  d_->empty.frame = Eigen::Matrix3d::Identity();
}

SceneView::~SceneView() {
  if (d_->gl == Impl::Gl::Ok && context() && context()->isValid()) {
    makeCurrent();
    d_->renderer.release();
    doneCurrent();
  }
  if (d_->own && d_->own_surface && d_->own->makeCurrent(d_->own_surface.get())) {
    d_->own_renderer.release();
    d_->own->doneCurrent();
  }
}

void SceneView::setModel(const camber::Model& model) {
  d_->run.reset();
  d_->scene = render::buildScene(model);
  d_->model_note.clear();
  try {
    d_->sampler.emplace(model);
    d_->pose = d_->sampler->at(0.0);
  } catch (const std::exception& e) {
    // Cannot be assembled: shown at the reference configuration (every coordinate 0)
    d_->sampler.reset();
    d_->pose = render::Pose{};
    d_->pose.bodies.assign(model.bodies.size(), render::BodyPose{});
    d_->model_note = QString::fromStdString(e.what());
  }
  d_->t = 0.0;
  d_->framed = false;
  d_->adjusted = false;
  update();
}

void SceneView::setRun(std::shared_ptr<const camber::session::ManeuverRun> run) {
  if (!run) {
    clear();
    return;
  }
  d_->run = std::move(run);
  d_->scene = render::buildScene(d_->run->model, &d_->run->result);
  d_->model_note.clear();
  try {
    d_->sampler.emplace(d_->run->model, &d_->run->result);
    d_->t = d_->sampler->startTime();
    d_->pose = d_->sampler->at(d_->t);
  } catch (const std::exception& e) {
    d_->sampler.reset();
    d_->pose = render::Pose{};
    d_->pose.bodies.assign(d_->run->model.bodies.size(), render::BodyPose{});
    d_->model_note = QString::fromStdString(e.what());
    d_->t = 0.0;
  }
  d_->framed = false;
  d_->adjusted = false;
  update();
}

void SceneView::clear() {
  d_->run.reset();
  d_->scene.reset();
  d_->sampler.reset();
  d_->pose = render::Pose{};
  d_->t = 0.0;
  d_->framed = false;
  d_->model_note.clear();
  update();
}

void SceneView::setTime(double t) {
  if (!d_->sampler || !d_->sampler->hasRun() || !std::isfinite(t)) return;
  t = std::clamp(t, d_->sampler->startTime(), d_->sampler->endTime());
  render::Pose next = d_->sampler->at(t);
  // The preset's view is framed again at every pose (as `camber render` frames each frame); once
  // the mouse has moved it, the camera follows the vehicle with the user's offsets instead
  if (d_->framed && d_->adjusted) d_->camera = render::followCamera(d_->camera, *d_->scene, d_->pose, next, d_->preset);
  else d_->framed = false;
  d_->pose = std::move(next);
  d_->t = t;
  update();
}

double SceneView::time() const { return d_->t; }
double SceneView::endTime() const { return d_->sampler && d_->sampler->hasRun() ? d_->sampler->endTime() : 0.0; }

void SceneView::setShowForces(bool on) {
  d_->forces = on;
  update();
}
bool SceneView::showForces() const { return d_->forces; }

void SceneView::setCameraPreset(const QString& name) {
  const auto p = render::parsePreset(name.trimmed().toLower().toStdString());
  if (!p) return;
  d_->preset = *p;
  d_->framed = false;  // framed for the widget's aspect at the next paint (or image)
  d_->adjusted = false;
  update();
}

QString SceneView::cameraPreset() const { return QString::fromLatin1(render::presetName(d_->preset)); }

void SceneView::initializeGL() {
  try {
    d_->renderer.initialize(&qtProcAddress);
    d_->gl = Impl::Gl::Ok;
    d_->gl_error.clear();
  } catch (const std::exception& e) {
    d_->gl = Impl::Gl::Failed;
    d_->gl_error = tr("3D view unavailable: %1").arg(QString::fromStdString(e.what()));
  }
}

void SceneView::paintGL() {
  if (d_->gl != Impl::Gl::Ok) return;
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(std::lround(width() * dpr)), h = static_cast<int>(std::lround(height() * dpr));
  if (!d_->framed && d_->scene) {
    d_->camera = render::presetCamera(*d_->scene, d_->pose, d_->preset, d_->aspect(size()));
    d_->framed = true;
  }
  try {
    render::RenderOptions o;
    o.forces = d_->forces;
    d_->renderer.render(d_->current(), d_->pose, d_->camera, w, h, o);
  } catch (const std::exception& e) {
    d_->gl_error = QString::fromStdString(e.what());
  }
}

QImage SceneView::renderImage(QSize size) {
  if (size.width() < 1 || size.height() < 1) return {};
  render::OrbitCamera cam = d_->camera;
  if (!d_->framed && d_->scene) cam = render::presetCamera(*d_->scene, d_->pose, d_->preset, d_->aspect(size));
  render::RenderOptions o;
  o.forces = d_->forces;
  QOpenGLFramebufferObjectFormat ff;
  ff.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
  ff.setSamples(4);
  auto draw = [&](render::GlRenderer& r) -> QImage {
    QOpenGLFramebufferObject fbo(size, ff);
    if (!fbo.isValid()) {
      d_->gl_error = tr("cannot create a %1 x %2 framebuffer").arg(size.width()).arg(size.height());
      return {};
    }
    fbo.bind();
    try {
      r.render(d_->current(), d_->pose, cam, size.width(), size.height(), o);
    } catch (const std::exception& e) {
      d_->gl_error = QString::fromStdString(e.what());
      fbo.release();
      return {};
    }
    fbo.release();
    return fbo.toImage().convertToFormat(QImage::Format_RGB32);  // flipped to raster rows
  };
  // The widget's context once it exists (shown at least once) ...
  if (d_->gl == Impl::Gl::Ok && context() && context()->isValid()) {
    makeCurrent();
    QImage img = draw(d_->renderer);
    doneCurrent();
    return img;
  }
  // ... else a context of our own
  if (!glAvailable()) return {};
  if (!d_->own->makeCurrent(d_->own_surface.get())) {
    d_->gl_error = tr("3D view unavailable: cannot make the OpenGL context current");
    return {};
  }
  QImage img = draw(d_->own_renderer);
  d_->own->doneCurrent();
  return img;
}

bool SceneView::exportPng(const QString& path, QSize size, QString* error) {
  const QImage img = renderImage(size);
  if (img.isNull()) {
    if (error) *error = glError().isEmpty() ? tr("the 3D view could not be rendered") : glError();
    return false;
  }
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly)) {
    if (error) *error = tr("cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  if (!img.save(&f, "PNG") || !f.commit()) {
    if (error) *error = tr("cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

bool SceneView::glAvailable() const {
  if (d_->gl == Impl::Gl::Ok) return true;
  if (d_->gl == Impl::Gl::Failed) return false;
  // Not initialised yet (never shown): try a context of our own with the widget's format and
  // the renderer in it, once. A platform without OpenGL (QT_QPA_PLATFORM=offscreen without a
  // GLX-capable display, minimal, ...) fails here with the reason.
  if (d_->own) return d_->own_renderer.initialized();
  if (d_->own_failed) return false;
  auto fail = [&](const QString& why) {
    d_->own_failed = true;
    d_->own_surface.reset();
    d_->own.reset();
    d_->gl_error = tr("3D view unavailable: %1").arg(why);
    return false;
  };
  if (!QGuiApplication::instance()) return fail(tr("no QGuiApplication"));
  // Platforms on which QOpenGLWidget cannot draw (Qt prints "QOpenGLWidget is not supported on
  // this platform"; Qt 6.4 even crashes flushing a window that holds one on "offscreen")
  const QString platform = QGuiApplication::platformName();
  for (const char* p : {"offscreen", "minimal", "linuxfb", "vnc"})
    if (platform == QLatin1String(p))
      return fail(tr("the Qt platform \"%1\" has no OpenGL widgets (run on a display: xcb or wayland, e.g. under xvfb-run)")
                      .arg(platform));
  d_->own = std::make_unique<QOpenGLContext>();
  d_->own->setFormat(format());
  if (!d_->own->create())
    return fail(tr("the platform \"%1\" cannot create an OpenGL context").arg(QGuiApplication::platformName()));
  d_->own_surface = std::make_unique<QOffscreenSurface>();
  d_->own_surface->setFormat(d_->own->format());
  d_->own_surface->create();
  if (!d_->own_surface->isValid() || !d_->own->makeCurrent(d_->own_surface.get()))
    return fail(tr("the platform \"%1\" cannot make an OpenGL context current").arg(QGuiApplication::platformName()));
  try {
    d_->own_renderer.initialize(&qtProcAddress);
  } catch (const std::exception& e) {
    d_->own->doneCurrent();
    return fail(QString::fromStdString(e.what()));
  }
  d_->own->doneCurrent();
  return true;
}

QString SceneView::glError() const {
  if (!d_->gl_error.isEmpty()) return d_->gl_error;
  return d_->model_note;
}

void SceneView::mousePressEvent(QMouseEvent* e) {
  d_->last = e->position().toPoint();
  const bool pan = e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier));
  d_->drag = pan ? Impl::Drag::Pan : e->button() == Qt::LeftButton ? Impl::Drag::Orbit : Impl::Drag::None;
  e->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent* e) {
  if (d_->drag == Impl::Drag::None || !d_->scene) return;
  const QPoint p = e->position().toPoint(), dp = p - d_->last;
  d_->last = p;
  if (!d_->framed) {
    d_->camera = render::presetCamera(*d_->scene, d_->pose, d_->preset, d_->aspect(size()));
    d_->framed = true;
  }
  const double h = std::max(1, height());
  d_->adjusted = true;
  if (d_->drag == Impl::Drag::Orbit) d_->camera.orbit(-dp.x() * 0.01, dp.y() * 0.01);
  else d_->camera.pan(dp.x() / h, -dp.y() / h);
  d_->camera.fitClipping(d_->scene->extent);
  update();
  e->accept();
}

void SceneView::mouseReleaseEvent(QMouseEvent* e) {
  d_->drag = Impl::Drag::None;
  e->accept();
}

void SceneView::wheelEvent(QWheelEvent* e) {
  if (!d_->scene) return;
  if (!d_->framed) {
    d_->camera = render::presetCamera(*d_->scene, d_->pose, d_->preset, d_->aspect(size()));
    d_->framed = true;
  }
  d_->adjusted = true;
  d_->camera.zoom(std::pow(0.9985, e->angleDelta().y()));
  d_->camera.fitClipping(d_->scene->extent);
  update();
  e->accept();
}

}  // namespace camber::view3d
