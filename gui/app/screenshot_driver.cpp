#include "gui/app/screenshot_driver.hpp"

#include <cstdio>

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QEventLoop>
#include <QPixmap>
#include <QTabWidget>
#include <QTimer>
#include <QUndoStack>

#include "gui/app/main_window.hpp"
#include "gui/app/maneuver_form.hpp"
#include "gui/app/parameter_table.hpp"
#include "gui/app/project_controller.hpp"
#include "gui/panels/panels.hpp"
#include "gui/view3d/scene_view.hpp"

namespace camber::gui {

ScreenshotDriver::ScreenshotDriver(MainWindow* window, Options options, QObject* parent)
    : QObject(parent), w_(window), o_(std::move(options)) {
  connect(w_, &MainWindow::runFinished, this, [this](OutcomePtr outcome) {
    if (!waiting_) return;
    waiting_ = false;
    if (outcome->status != RunOutcome::Status::Ok) {
      std::fprintf(stderr, "camber-gui: screenshots: run failed: %s\n", outcome->error.toLocal8Bit().constData());
      emit finished(1);
      return;
    }
    std::printf("  %s: %.1f s\n", outcome->request.title.toLocal8Bit().constData(), outcome->seconds);
    std::fflush(stdout);
    QTimer::singleShot(0, this, &ScreenshotDriver::next);
  });
}

void ScreenshotDriver::settle(int ms) {
  // Lets layouts, chart animations and the GL view catch up before a grab.
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

bool ScreenshotDriver::grabWindow(const QString& name) {
  settle(400);
  const QString path = QDir(o_.dir).filePath(name + ".png");
  const QPixmap pm = w_->grab();
  if (pm.isNull() || !pm.save(path)) {
    std::fprintf(stderr, "camber-gui: screenshots: cannot write %s\n", path.toLocal8Bit().constData());
    return false;
  }
  saved_ << path;
  std::printf("  %s (%d x %d)\n", path.toLocal8Bit().constData(), pm.width(), pm.height());
  std::fflush(stdout);
  return true;
}

bool ScreenshotDriver::grabScene(const QString& name) {
  settle(200);
  const QString path = QDir(o_.dir).filePath(name + ".png");
  if (!w_->sceneView()->glAvailable()) {
    std::fprintf(stderr, "camber-gui: screenshots: no OpenGL for the 3D view (%s)\n",
                 w_->sceneView()->glError().toLocal8Bit().constData());
    return true;  // the window grabs still show what the view says
  }
  if (!w_->exportScene(path, QSize(1280, 720))) return false;
  saved_ << path;
  std::printf("  %s (1280 x 720)\n", path.toLocal8Bit().constData());
  std::fflush(stdout);
  return true;
}

void ScreenshotDriver::add(const QString& what, std::function<bool()> action, bool waitForRun) {
  steps_.push_back(Step{what, std::move(action), waitForRun});
}

void ScreenshotDriver::start() {
  QDir().mkpath(o_.dir);
  clock_.start();
  MainWindow* w = w_;
  auto time = [w](double t) {
    w->playbackBar()->setTime(t);
    w->sceneView()->setTime(t);
    w->timeHistoryPanel()->setCursorTime(t);
  };
  add("project", [this, w] {
    w->parametersDock()->raise();
    return grabWindow("01-project-parameters");
  });
  add("step steer form", [this, w] {
    w->maneuverDock()->raise();
    w->maneuverForm()->setCurrentManeuver(0);
    return grabWindow("02-maneuver-form-step-steer");
  });
  add("run step steer", [w] { return w->runManeuver(0); }, true);
  add("step steer views", [this, w, time] {
    w->parametersDock()->raise();
    w->showView(MainWindow::View::TimeHistories);
    time(2.5);  // in the turn, just after the steering ramp
    if (!grabWindow("03-step-steer-time-histories")) return false;
    w->setCameraPreset("iso");
    return grabScene("04-step-steer-3d");
  });
  add("edit l0_f", [this, w] {
    const auto rows = w->controller()->document().parameters();
    for (const auto& r : rows)
      if (r.name == "l0_f") {
        QString error;
        if (!w->controller()->setParameterValue(r.name, r.value * 1.2, &error)) return false;
      }
    w->parameterTable()->setFilter("l0_");
    return grabWindow("05-stale-after-edit");
  });
  add("re-run step steer", [w] { return w->runManeuver(0); }, true);
  add("overlay", [this, w, time] {
    time(2.5);
    return grabWindow("06-step-steer-overlay-after-edit");
  });
  add("undo, run bumps", [w] {
    w->controller()->undoStack()->undo();
    w->parameterTable()->setFilter(QString());
    w->maneuverForm()->setCurrentManeuver(1);
    return w->runManeuver(1);
  }, true);
  add("bump views", [this, w, time] {
    w->maneuverDock()->raise();
    time(0.68);  // the front axle on the crest of the first bump
    w->setCameraPreset("side");
    return grabWindow("07-speed-bumps-time-histories") && grabScene("08-speed-bumps-3d");
  });
  if (o_.sensitivity) {
    add("sensitivity", [w] { return w->runSensitivity(); }, true);
    add("sensitivity view", [this, w] {
      w->parametersDock()->raise();
      return grabWindow("09-sensitivity");
    });
  }
  QString study = o_.study;
  if (study.isEmpty()) {
    const auto names = w->controller()->document().studyNames();
    study = names.empty() ? QString("none") : QString::fromStdString(names.front());
  }
  if (study != "none") {
    add("studies", [w, study] { return w->runStudy(study == "all" ? QString() : study); }, true);
    add("study views", [this, w] {
      if (w->designSpacePanel()->pointCount() > 0) {
        w->showView(MainWindow::View::DesignSpace);
        if (!grabWindow("10-design-space")) return false;
      }
      if (w->historyPanel()->studyCount() > 0) {
        w->showView(MainWindow::View::OptimizationHistory);
        if (!grabWindow("11-optimization-history")) return false;
      }
      return true;
    });
  }
  add("done", [this] {
    std::printf("camber-gui: %lld screenshots in %s (%.0f s)\n", static_cast<long long>(saved_.size()),
                o_.dir.toLocal8Bit().constData(), clock_.elapsed() / 1000.0);
    emit finished(0);
    return true;
  });
  QTimer::singleShot(800, this, &ScreenshotDriver::next);  // the window is shown and laid out
}

void ScreenshotDriver::next() {
  if (next_ >= steps_.size()) return;
  const Step& s = steps_[next_++];
  waiting_ = s.waitForRun;
  if (!s.action()) {
    std::fprintf(stderr, "camber-gui: screenshots: step \"%s\" failed: %s\n", s.what.toLocal8Bit().constData(),
                 w_->lastError().toLocal8Bit().constData());
    waiting_ = false;
    emit finished(1);
    return;
  }
  if (!s.waitForRun && next_ < steps_.size()) QTimer::singleShot(0, this, &ScreenshotDriver::next);
}

}  // namespace camber::gui
