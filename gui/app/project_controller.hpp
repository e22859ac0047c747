#pragma once
// The open project of the application: a session::ProjectDocument, its file, its undo stack and
// whether it has unsaved edits. Every edit goes through an undoable command that stores the
// document before and after (snapshots: undo and redo restore a whole document, so no edit can
// leave the stack inconsistent). Edits are validated by the engine (InputError messages: the
// project file, the JSON pointer and what was expected) and refused, unchanged, when invalid.
#include <functional>
#include <optional>
#include <string>

#include <QObject>
#include <QString>
#include <QStringList>
#include <nlohmann/json.hpp>

#include "engine/session/session.hpp"

QT_BEGIN_NAMESPACE
class QUndoStack;
QT_END_NAMESPACE

namespace camber::gui {

class ProjectController : public QObject {
  Q_OBJECT
 public:
  explicit ProjectController(QObject* parent = nullptr);
  ~ProjectController() override;

  bool hasDocument() const { return doc_.has_value(); }
  const session::ProjectDocument& document() const { return *doc_; }  // requires hasDocument()
  QString filePath() const;     // absolute; empty without a document
  QString displayName() const;  // the file name, or "untitled" for a new project
  bool isUntitled() const { return untitled_; }  // never saved: Save asks for a file
  bool isDirty() const;
  QUndoStack* undoStack() const { return undo_; }

  // File operations: false with the reason in `error` (the loader's message for a broken project:
  // file, JSON pointer, expectation). Saving writes document().text() with QSaveFile: a failed
  // save leaves the target file as it was.
  bool open(const QString& path, QString* error);
  bool newFromModel(const QString& modelPath, const QStringList& maneuverFiles, QString* error);
  bool save(QString* error);                          // to filePath() (not for untitled documents)
  bool saveAs(const QString& path, QString* error);   // rewrites relative paths (setFile)
  void close();

  // Undoable edits: false with the engine's message when refused (nothing changes then).
  bool setParameterValue(const std::string& name, double value, QString* error);
  bool clearParameterValue(const std::string& name, QString* error);
  bool setParameterBounds(const std::string& name, double lower, double upper, QString* error);
  bool setDesignVariable(const std::string& name, bool on, QString* error);
  bool setManeuver(size_t index, const nlohmann::json& maneuver, const QString& what, QString* error);
  bool applyDesignPoint(const nlohmann::json& results, const nlohmann::json& point, QString* error);

  // What a run depends on (values, bounds, design variables, the maneuver): results computed
  // under another signature are stale.
  std::string maneuverSignature(size_t index) const;
  std::string projectSignature() const;
  // A short name of the current values for run labels: "as opened" or the last edit's text.
  QString valuesLabel() const;

  // Unit of a parameter (for edit texts and tooltips), empty when unknown.
  QString parameterUnit(const std::string& name) const;

 signals:
  void documentReplaced();  // a document was opened, created or closed
  void documentChanged();   // the values changed (edit, undo, redo) or the document was replaced
  void fileChanged(const QString& path);
  void dirtyChanged(bool dirty);

 private:
  friend class SnapshotCommand;
  void restore(const nlohmann::json& doc, const std::string& file);
  bool edit(const QString& text, const std::function<void(session::ProjectDocument&)>& change, QString* error);
  bool writeText(const QString& path, const std::string& text, QString* error) const;
  void replace(session::ProjectDocument doc, bool untitled);
  nlohmann::json normalised() const;

  std::optional<session::ProjectDocument> doc_;
  QUndoStack* undo_;
  bool untitled_ = false;
};

// Formats a value with its unit for labels and messages ("0.25 m", "3e+05 N/m").
QString withUnit(double value, const QString& unit);

}  // namespace camber::gui
