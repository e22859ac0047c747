#pragma once
// `camber-gui --screenshots DIR`: drives the main window through the bundled project (both
// maneuvers, an edit with its stale marking and the overlay, a sensitivity analysis, the
// quick-start map and optimum) and saves a screenshot of each main view into DIR, then quits.
// tools/screenshots.sh runs it under xvfb-run (a real X server, so the 3D view has OpenGL).
#include <functional>
#include <vector>

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QStringList>

namespace camber::gui {

class MainWindow;

class ScreenshotDriver : public QObject {
  Q_OBJECT
 public:
  struct Options {
    QString dir;
    bool sensitivity = true;  // the sensitivity analysis (F7)
    // The project's studies to run: a study's name, "all" (every study in order) or "none";
    // empty: the project's first study (the quick start's 16-point map).
    QString study;
  };
  ScreenshotDriver(MainWindow* window, Options options, QObject* parent = nullptr);
  void start();
  QStringList saved() const { return saved_; }

 signals:
  void finished(int exitCode);

 private:
  struct Step {
    QString what;
    std::function<bool()> action;  // false: the script fails
    bool waitForRun = false;       // the action started a run: go on when it finishes
  };
  void add(const QString& what, std::function<bool()> action, bool waitForRun = false);
  void next();
  bool grabWindow(const QString& name);
  bool grabScene(const QString& name);
  void settle(int ms);

  MainWindow* w_;
  Options o_;
  std::vector<Step> steps_;
  size_t next_ = 0;
  bool waiting_ = false;
  QStringList saved_;
  QElapsedTimer clock_;
};

}  // namespace camber::gui
