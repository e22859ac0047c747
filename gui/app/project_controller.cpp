#include "gui/app/project_controller.hpp"

#include <QDir>
#include <QFileInfo>
#include <QSaveFile>
#include <QUndoCommand>
#include <QUndoStack>

namespace camber::gui {

// One edit: the document (and the file its relative paths were written for) before and after.
class SnapshotCommand : public QUndoCommand {
 public:
  SnapshotCommand(ProjectController* c, const QString& text, nlohmann::json before, std::string beforeFile,
                  nlohmann::json after, std::string afterFile)
      : QUndoCommand(text), c_(c), before_(std::move(before)), after_(std::move(after)),
        beforeFile_(std::move(beforeFile)), afterFile_(std::move(afterFile)) {}
  void undo() override { c_->restore(before_, beforeFile_); }
  void redo() override { c_->restore(after_, afterFile_); }

 private:
  ProjectController* c_;
  nlohmann::json before_, after_;
  std::string beforeFile_, afterFile_;
};

QString withUnit(double value, const QString& unit) {
  const QString v = QString::number(value, 'g', 6);
  if (unit.isEmpty() || unit == "-") return v;
  return v + " " + unit;
}

ProjectController::ProjectController(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)) {
  connect(undo_, &QUndoStack::cleanChanged, this, [this](bool) { emit dirtyChanged(isDirty()); });
}

ProjectController::~ProjectController() = default;

QString ProjectController::filePath() const { return doc_ ? QString::fromStdString(doc_->file()) : QString(); }

QString ProjectController::displayName() const {
  if (!doc_) return {};
  if (untitled_) return tr("untitled");
  return QFileInfo(filePath()).fileName();
}

bool ProjectController::isDirty() const { return doc_ && (untitled_ || !undo_->isClean()); }

void ProjectController::replace(session::ProjectDocument doc, bool untitled) {
  undo_->clear();
  doc_ = std::move(doc);
  untitled_ = untitled;
  undo_->setClean();
  emit documentReplaced();
  emit documentChanged();
  emit fileChanged(filePath());
  emit dirtyChanged(isDirty());
}

bool ProjectController::open(const QString& path, QString* error) {
  const QString abs = QFileInfo(path).absoluteFilePath();
  try {
    replace(session::ProjectDocument::open(abs.toStdString()), false);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
}

bool ProjectController::newFromModel(const QString& modelPath, const QStringList& maneuverFiles, QString* error) {
  const QFileInfo model(modelPath);
  // The project is anchored beside the model until it is saved somewhere (Save As).
  const QString projectPath = model.absoluteDir().filePath(model.completeBaseName() + "-project.json");
  std::vector<std::string> maneuvers;
  for (const QString& f : maneuverFiles) maneuvers.push_back(QFileInfo(f).absoluteFilePath().toStdString());
  try {
    replace(session::ProjectDocument::fromModel(model.absoluteFilePath().toStdString(), maneuvers,
                                                projectPath.toStdString()),
            true);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
}

void ProjectController::close() {
  undo_->clear();
  doc_.reset();
  untitled_ = false;
  emit documentReplaced();
  emit documentChanged();
  emit fileChanged(QString());
  emit dirtyChanged(false);
}

bool ProjectController::writeText(const QString& path, const std::string& text, QString* error) const {
  if (QFileInfo(path).isDir()) {
    if (error) *error = tr("%1 is a directory").arg(path);
    return false;
  }
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly)) {
    if (error) *error = tr("cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  const QByteArray bytes = QByteArray::fromStdString(text);
  if (f.write(bytes) != bytes.size()) {
    if (error) *error = tr("cannot write %1: %2").arg(path, f.errorString());
    f.cancelWriting();
    return false;
  }
  if (!f.commit()) {
    if (error) *error = tr("cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

bool ProjectController::save(QString* error) {
  if (!doc_) {
    if (error) *error = tr("no project is open");
    return false;
  }
  if (untitled_) {
    if (error) *error = tr("the project has no file yet: use Save As");
    return false;
  }
  if (!writeText(filePath(), doc_->text(), error)) return false;
  undo_->setClean();
  emit dirtyChanged(isDirty());
  return true;
}

bool ProjectController::saveAs(const QString& path, QString* error) {
  if (!doc_) {
    if (error) *error = tr("no project is open");
    return false;
  }
  const QString abs = QFileInfo(path).absoluteFilePath();
  session::ProjectDocument moved = *doc_;
  try {
    moved.setFile(abs.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  if (!writeText(abs, moved.text(), error)) return false;
  const bool fileChange = abs != filePath();
  doc_ = std::move(moved);
  untitled_ = false;
  undo_->setClean();
  if (fileChange) emit fileChanged(filePath());
  emit documentChanged();  // the relative paths may have been rewritten
  emit dirtyChanged(isDirty());
  return true;
}

void ProjectController::restore(const nlohmann::json& doc, const std::string& file) {
  session::ProjectDocument d(doc, file);
  // After a Save As to another folder the snapshot's relative paths are rebased on the new file.
  if (doc_ && doc_->file() != file) d.setFile(doc_->file());
  doc_ = std::move(d);
  emit documentChanged();
}

bool ProjectController::edit(const QString& text, const std::function<void(session::ProjectDocument&)>& change,
                             QString* error) {
  if (!doc_) {
    if (error) *error = tr("no project is open");
    return false;
  }
  session::ProjectDocument next = *doc_;
  try {
    change(next);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  if (next.json() == doc_->json()) return true;  // nothing changed: no command
  undo_->push(new SnapshotCommand(this, text, doc_->json(), doc_->file(), next.json(), next.file()));
  return true;
}

QString ProjectController::parameterUnit(const std::string& name) const {
  if (!doc_) return {};
  try {
    for (const session::ParameterRow& r : doc_->parameters())
      if (r.name == name) return QString::fromStdString(r.unit);
  } catch (const std::exception&) {
  }
  return {};
}

bool ProjectController::setParameterValue(const std::string& name, double value, QString* error) {
  const QString text = QString::fromStdString(name) + " = " + withUnit(value, parameterUnit(name));
  return edit(text, [&](session::ProjectDocument& d) { d.setValue(name, value); }, error);
}

bool ProjectController::clearParameterValue(const std::string& name, QString* error) {
  return edit(tr("%1 back to the model's value").arg(QString::fromStdString(name)),
              [&](session::ProjectDocument& d) { d.clearValue(name); }, error);
}

bool ProjectController::setParameterBounds(const std::string& name, double lower, double upper, QString* error) {
  const QString unit = parameterUnit(name);
  const QString text = tr("%1 bounds [%2, %3]")
                           .arg(QString::fromStdString(name), QString::number(lower, 'g', 6), withUnit(upper, unit));
  return edit(text, [&](session::ProjectDocument& d) { d.setBounds(name, lower, upper); }, error);
}

bool ProjectController::setDesignVariable(const std::string& name, bool on, QString* error) {
  const QString text = on ? tr("%1 a design variable").arg(QString::fromStdString(name))
                          : tr("%1 not a design variable").arg(QString::fromStdString(name));
  return edit(text, [&](session::ProjectDocument& d) { d.setDesignVariable(name, on); }, error);
}

bool ProjectController::setManeuver(size_t index, const nlohmann::json& maneuver, const QString& what,
                                    QString* error) {
  return edit(what, [&](session::ProjectDocument& d) { d.setManeuver(index, maneuver); }, error);
}

bool ProjectController::applyDesignPoint(const nlohmann::json& results, const nlohmann::json& point,
                                         QString* error) {
  // The edit's text names the values applied ("design point l0_f = 0.2 m, l0_r = 0.3 m").
  QStringList parts;
  if (results.contains("design_variables") && point.contains("b") && point["b"].is_array()) {
    const auto& vars = results["design_variables"];
    for (size_t j = 0; j < vars.size() && j < point["b"].size(); ++j) {
      if (!point["b"][j].is_number()) continue;
      const std::string name = vars[j].value("name", std::string());
      parts << QString::fromStdString(name) + " = " +
                   withUnit(point["b"][j].get<double>(), QString::fromStdString(vars[j].value("unit", std::string())));
    }
  }
  const QString text = parts.isEmpty() ? tr("design point") : tr("design point %1").arg(parts.join(", "));
  return edit(text, [&](session::ProjectDocument& d) { d.applyDesignPoint(results, point); }, error);
}

namespace {
std::string digest(const nlohmann::json& j) {
  const std::string s = j.dump();
  // FNV-1a 64: a short stable text for comparisons.
  unsigned long long h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}
}  // namespace

// The document with every file reference resolved (so that a Save As to another folder, which
// rewrites relative paths, changes no signature) and without the texts that do not change a run.
nlohmann::json ProjectController::normalised() const {
  nlohmann::json j = doc_->json();
  for (const char* key : {"name", "description", "outputs"}) j.erase(key);
  if (j.contains("model") && j["model"].is_string()) {
    const QString model = QString::fromStdString(j["model"].get<std::string>());
    const QString abs = QFileInfo(QFileInfo(filePath()).dir(), model).absoluteFilePath();
    j["model"] = QDir::cleanPath(abs).toStdString();
  }
  nlohmann::json maneuvers = nlohmann::json::array();
  const auto& entries = doc_->json().value("maneuvers", nlohmann::json::array());
  for (size_t i = 0; i < entries.size(); ++i) {
    nlohmann::json e = entries[i].is_object() ? entries[i] : nlohmann::json::object();
    e.erase("file");
    e.erase("inline");
    try {
      e["resolved"] = doc_->maneuver(i);
    } catch (const std::exception&) {
      e["resolved"] = entries[i];
    }
    maneuvers.push_back(std::move(e));
  }
  j["maneuvers"] = std::move(maneuvers);
  return j;
}

std::string ProjectController::maneuverSignature(size_t index) const {
  if (!doc_) return {};
  nlohmann::json j = normalised();
  j.erase("studies");
  nlohmann::json m = index < j["maneuvers"].size() ? j["maneuvers"][index] : nlohmann::json();
  j["maneuvers"] = std::move(m);
  return digest(j);
}

std::string ProjectController::projectSignature() const {
  if (!doc_) return {};
  return digest(normalised());
}

QString ProjectController::valuesLabel() const {
  if (!doc_ || undo_->index() == 0) return tr("as opened");
  return undo_->text(undo_->index() - 1);
}

}  // namespace camber::gui
