#pragma once
// The 3D view of the Camber application: the engine's scene (engine/render) drawn by the engine's
// GL renderer in a QOpenGLWidget (the same scene code `camber render` uses off screen through
// OSMesa), with an orbit/pan/zoom camera, and a playback bar that drives the time of a run.
#include <memory>

#include <QImage>
#include <QOpenGLWidget>
#include <QString>
#include <QWidget>

#include "engine/session/session.hpp"

namespace camber::view3d {

class SceneView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;
  // The model at its assembled configuration (no run yet), or a run to play back.
  void setModel(const camber::Model& model);
  void setRun(std::shared_ptr<const camber::session::ManeuverRun> run);
  void clear();
  void setTime(double t);  // [s], clamped to the run
  double time() const;
  double endTime() const;  // 0 without a run
  void setShowForces(bool on);  // tire forces as arrows
  // "chase", "side", "top", "iso": frames the vehicle; the mouse then orbits (left drag), pans
  // (middle drag or Shift + left drag) and zooms (wheel) from there.
  void setCameraPreset(const QString& name);
  // The current frame (also when the widget is hidden: rendered into an FBO) and its PNG export
  // (QSaveFile; false with the reason on failure).
  QImage renderImage(QSize size);
  bool exportPng(const QString& path, QSize size, QString* error = nullptr);
  // Whether the GL context could be created and the renderer initialised (false under a platform
  // without OpenGL); the reason otherwise.
  bool glAvailable() const;
  QString glError() const;

  // Additions to the declared interface (not used by the application so far):
  QString cameraPreset() const;  // the last preset set ("chase" initially)
  bool showForces() const;

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

// Play, pause, scrub (slider), speed (0.25x to 4x of real time), time label in s.
class PlaybackBar : public QWidget {
  Q_OBJECT
 public:
  explicit PlaybackBar(QWidget* parent = nullptr);
  ~PlaybackBar() override;  // addition (the private state is held by pointer)
  void setRange(double t0, double t1);  // [s]
  void setTime(double t);               // moves the slider without emitting timeChanged
  double time() const;
  void play();
  void pause();
  bool playing() const;
  void setSpeed(double factor);
  double speed() const;  // addition: the current factor
 signals:
  void timeChanged(double t);

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
  void tick();
  void showTime();
};

}  // namespace camber::view3d
