#pragma once
// The maneuver form: the members of one maneuver of the project (docs/maneuvers.md), grouped by
// what they drive (run, steering input, objective window, bumps, road, integrator), with their
// units. A field is committed when its editing finishes: the maneuver document with that member
// changed goes to ProjectDocument::setManeuver as an undoable edit; the engine's validation
// message is shown and the field reverts when the edit is refused.
#include <vector>

#include <QString>
#include <QStringList>
#include <QWidget>

QT_BEGIN_NAMESPACE
class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QVBoxLayout;
QT_END_NAMESPACE

namespace camber::gui {

class ProjectController;

class ManeuverForm : public QWidget {
  Q_OBJECT
 public:
  struct Spec;  // one field: its JSON pointer, label, unit, the maneuver kinds it applies to
  explicit ManeuverForm(ProjectController* controller, QWidget* parent = nullptr);
  int currentManeuver() const;  // -1 without a document
  void setCurrentManeuver(int index);
  // The pointers (in the maneuver document: "/t_end", "/steering/rate", ...) of the fields the
  // form shows for the current maneuver, their texts, and an edit as typing into a field does it
  // (false when refused, the message then in errorText()).
  QStringList fieldPointers() const;
  QString fieldText(const QString& pointer) const;
  QString fieldUnit(const QString& pointer) const;
  bool setField(const QString& pointer, const QString& text);
  QString errorText() const;

 signals:
  void currentManeuverChanged(int index);
  void editRejected(const QString& message);

 private:
  struct Field {
    const Spec* spec;
    QLineEdit* edit;
    QLabel* note;
  };
  void rebuildSelector();
  void rebuildFields();
  void refreshValues();
  bool commit(const Spec& spec, const QString& text);
  void showError(const QString& message);
  QString noteFor(const Spec& spec, const QString& text) const;

  ProjectController* controller_;
  QComboBox* selector_;
  QLabel* kind_;
  QWidget* fieldsHost_;
  QVBoxLayout* fieldsLayout_;
  QLabel* error_;
  std::vector<Field> fields_;
  QString shownKind_;
  bool rebuilding_ = false;
};

}  // namespace camber::gui
