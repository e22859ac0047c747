// camber-gui: the Camber desktop application.
//   camber-gui [PROJECT.json]              opens the project (default: the bundled quick start)
//   camber-gui --screenshots DIR [PROJECT] runs the bundled maneuvers and saves screenshots
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QTimer>

#include "gui/app/bundled.hpp"
#include "gui/app/main_window.hpp"
#include "gui/app/screenshot_driver.hpp"

int main(int argc, char** argv) {
  // Without a display Qt would abort with a plugin message: say what to do instead.
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
      qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    std::fprintf(stderr,
                 "camber-gui: no display (DISPLAY and WAYLAND_DISPLAY are not set): run it on a desktop, "
                 "under xvfb-run, or with QT_QPA_PLATFORM=offscreen\n");
    return 2;
  }
  QApplication app(argc, argv);
  QApplication::setOrganizationName("Camber");
  QApplication::setApplicationName("camber-gui");
  QApplication::setApplicationDisplayName("Camber");
  QApplication::setApplicationVersion(CAMBER_VERSION);

  QCommandLineParser cli;
  cli.setApplicationDescription(
      "Camber: dynamic response optimization of multibody vehicle models (SI units). Opens PROJECT.json "
      "(default: the bundled models/projects/quickstart.json).");
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("project", "Project file (camber-project/1) or model file to start a project from",
                            "[PROJECT.json]");
  QCommandLineOption shots("screenshots", "Run the bundled maneuvers and save screenshots of every view into DIR, then quit",
                           "DIR");
  QCommandLineOption noSens("no-sensitivity", "With --screenshots: skip the sensitivity analysis");
  QCommandLineOption study("study",
                           "With --screenshots: the study to run, \"all\" or \"none\" (default: the project's first study)",
                           "NAME");
  cli.addOption(shots);
  cli.addOption(noSens);
  cli.addOption(study);
  cli.process(app);

  QString project = cli.positionalArguments().value(0);
  if (project.isEmpty()) project = camber::gui::defaultProjectFile();

  camber::gui::MainWindow window;
  const bool screenshots = cli.isSet(shots);
  if (screenshots) {
    window.setInteractive(false);
    window.resize(1880, 1140);
  }
  window.show();
  if (!project.isEmpty()) {
    if (QFileInfo(project).suffix() == "json" && !QFileInfo::exists(project)) {
      std::fprintf(stderr, "camber-gui: %s: no such file\n", project.toLocal8Bit().constData());
      if (screenshots) return 2;
    }
    const bool ok = window.openFile(project);
    if (!ok && screenshots) {
      std::fprintf(stderr, "camber-gui: %s\n", window.lastError().toLocal8Bit().constData());
      return 2;
    }
  }
  if (screenshots) {
    auto* driver = new camber::gui::ScreenshotDriver(
        &window, {cli.value(shots), !cli.isSet(noSens), cli.value(study)}, &window);
    QObject::connect(driver, &camber::gui::ScreenshotDriver::finished, &app, [](int code) { QApplication::exit(code); });
    driver->start();
  }
  return app.exec();
}
