#include "gui/app/bundled.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStringList>

namespace camber::gui {

QString bundledFile(const QString& relative) {
  if (relative.isEmpty()) return {};
  if (QFileInfo(relative).isAbsolute()) return QFileInfo::exists(relative) ? relative : QString();
  const QString exeDir = QCoreApplication::applicationDirPath();
  // Build tree: build/gui/app/camber-gui and build/tests/test_gui sit two or three levels below
  // the repository; an installation keeps the data in PREFIX/share/camber.
  QStringList roots = {exeDir + "/../share/camber", exeDir + "/../../..", exeDir + "/../..", exeDir + "/.."};
  // CAMBER_DATA_DIR (a folder holding models/ and assets/) wins when set.
  const QString env = qEnvironmentVariable("CAMBER_DATA_DIR");
  if (!env.isEmpty()) roots.prepend(env);
  for (const QString& root : roots) {
    const QString candidate = QDir::cleanPath(root + "/" + relative);
    if (QFileInfo::exists(candidate)) return QFileInfo(candidate).canonicalFilePath();
  }
  return {};
}

QString defaultProjectFile() { return bundledFile("models/projects/quickstart.json"); }

QStringList bundledManeuverFiles() {
  QStringList out;
  for (const char* name : {"models/maneuvers/step-steer.json", "models/maneuvers/speed-bumps.json"}) {
    const QString f = bundledFile(name);
    if (!f.isEmpty()) out << f;
  }
  return out;
}

}  // namespace camber::gui
