#pragma once
// Files bundled with Camber (models/, assets/): found relative to the executable, in the build
// tree (build/gui/app/camber-gui -> the repository) or in an installation (PREFIX/bin/camber-gui
// -> PREFIX/share/camber), the way `camber study` finds them (app/cmd_study.cpp, bundled()), or
// in $CAMBER_DATA_DIR when that is set.
#include <QString>

namespace camber::gui {

// The absolute path of a bundled file or folder named relative to the repository
// ("models/projects/quickstart.json"), or an empty string when it cannot be found.
QString bundledFile(const QString& relative);

// The bundled default project (models/projects/quickstart.json) and maneuvers (the files of
// models/maneuvers/ used for a new project from a model file).
QString defaultProjectFile();
QStringList bundledManeuverFiles();

}  // namespace camber::gui
