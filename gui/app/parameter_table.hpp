#pragma once
// The parameter table: every named parameter of the project's model (ProjectDocument::parameters)
// with its value, unit, design bounds, design-variable flag and description. Value, bounds and
// the flag are edited in place; each edit is an undoable command of the ProjectController, and an
// edit the engine refuses (InputError) is not applied: its message is shown under the table.
#include <vector>

#include <QAbstractTableModel>
#include <QWidget>

#include "engine/session/session.hpp"

QT_BEGIN_NAMESPACE
class QLabel;
class QLineEdit;
class QSortFilterProxyModel;
class QTableView;
QT_END_NAMESPACE

namespace camber::gui {

class ProjectController;

class ParameterModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { Name, Value, Unit, Lower, Upper, Design, Description, ColumnCount };
  explicit ParameterModel(ProjectController* controller, QObject* parent = nullptr);
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  const session::ParameterRow* rowAt(int row) const;
  int rowOf(const QString& name) const;
  void refresh();  // re-read the rows from the document
 signals:
  void editRejected(const QString& message);

 private:
  ProjectController* controller_;
  std::vector<session::ParameterRow> rows_;
};

class ParameterTable : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterTable(ProjectController* controller, QWidget* parent = nullptr);
  ParameterModel* model() const { return model_; }
  QTableView* view() const { return view_; }
  // Edits as the table does them (tests, scripting): false when refused, with the message shown.
  bool editValue(const QString& name, const QString& text);
  QString errorText() const;
  void setFilter(const QString& text);
 signals:
  void editRejected(const QString& message);

 private:
  void showError(const QString& message);
  void contextMenu(const QPoint& pos);
  ProjectController* controller_;
  ParameterModel* model_;
  QSortFilterProxyModel* proxy_;
  QTableView* view_;
  QLineEdit* filter_;
  QLabel* error_;
};

}  // namespace camber::gui
