#include "gui/app/parameter_table.hpp"

#include <cmath>

#include <QFont>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QShortcut>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

#include "gui/app/project_controller.hpp"

namespace camber::gui {

namespace {
QString unitText(const std::string& unit) { return unit.empty() ? QStringLiteral("-") : QString::fromStdString(unit); }

// A number typed by the user: C locale, as the files write it ("0.25", "2.5e5"); false otherwise.
bool parseNumber(const QVariant& v, double* out) {
  bool ok = false;
  const double d = v.typeId() == QMetaType::Double ? v.toDouble(&ok) : v.toString().trimmed().toDouble(&ok);
  if (!ok || !std::isfinite(d)) return false;
  *out = d;
  return true;
}
}  // namespace

ParameterModel::ParameterModel(ProjectController* controller, QObject* parent)
    : QAbstractTableModel(parent), controller_(controller) {
  connect(controller_, &ProjectController::documentChanged, this, &ParameterModel::refresh);
  refresh();
}

void ParameterModel::refresh() {
  std::vector<session::ParameterRow> rows;
  if (controller_->hasDocument()) {
    try {
      rows = controller_->document().parameters();
    } catch (const std::exception& e) {
      emit editRejected(QString::fromStdString(e.what()));
    }
  }
  bool sameNames = rows.size() == rows_.size();
  for (size_t i = 0; sameNames && i < rows.size(); ++i) sameNames = rows[i].name == rows_[i].name;
  if (sameNames) {
    rows_ = std::move(rows);
    if (!rows_.empty()) emit dataChanged(index(0, 0), index(int(rows_.size()) - 1, ColumnCount - 1));
  } else {
    beginResetModel();
    rows_ = std::move(rows);
    endResetModel();
  }
}

int ParameterModel::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : int(rows_.size()); }
int ParameterModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

const session::ParameterRow* ParameterModel::rowAt(int row) const {
  return row >= 0 && row < int(rows_.size()) ? &rows_[size_t(row)] : nullptr;
}

int ParameterModel::rowOf(const QString& name) const {
  for (size_t i = 0; i < rows_.size(); ++i)
    if (QString::fromStdString(rows_[i].name) == name) return int(i);
  return -1;
}

QVariant ParameterModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal) return {};
  if (role == Qt::DisplayRole) {
    switch (section) {
      case Name: return tr("Parameter");
      case Value: return tr("Value");
      case Unit: return tr("Unit");
      case Lower: return tr("Lower");
      case Upper: return tr("Upper");
      case Design: return tr("Design");
      case Description: return tr("Description");
    }
  }
  if (role == Qt::ToolTipRole) {
    switch (section) {
      case Value: return tr("The value the project runs (bold: set by the project, else the model file's value)");
      case Lower: return tr("Lower design bound, in the parameter's unit");
      case Upper: return tr("Upper design bound, in the parameter's unit");
      case Design: return tr("A design variable of the project's studies");
    }
  }
  return {};
}

Qt::ItemFlags ParameterModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
  if (index.column() == Value || index.column() == Lower || index.column() == Upper) f |= Qt::ItemIsEditable;
  if (index.column() == Design) f |= Qt::ItemIsUserCheckable;
  return f;
}

QVariant ParameterModel::data(const QModelIndex& index, int role) const {
  const session::ParameterRow* r = rowAt(index.row());
  if (!r) return {};
  const QString unit = unitText(r->unit);
  switch (role) {
    case Qt::DisplayRole:
      switch (index.column()) {
        case Name: return QString::fromStdString(r->name);
        case Value: return QString::number(r->value, 'g', 6);
        case Unit: return unit;
        case Lower: return QString::number(r->lower, 'g', 6);
        case Upper: return QString::number(r->upper, 'g', 6);
        case Description: return QString::fromStdString(r->description);
      }
      return {};
    case Qt::EditRole:
      switch (index.column()) {
        case Value: return QString::number(r->value, 'g', 12);
        case Lower: return QString::number(r->lower, 'g', 12);
        case Upper: return QString::number(r->upper, 'g', 12);
      }
      return data(index, Qt::DisplayRole);
    case Qt::CheckStateRole:
      if (index.column() == Design) return r->design_variable ? Qt::Checked : Qt::Unchecked;
      return {};
    case Qt::FontRole:
      if ((index.column() == Value && r->overridden) ||
          ((index.column() == Lower || index.column() == Upper) && r->bounds_overridden)) {
        QFont f;
        f.setBold(true);
        return f;
      }
      return {};
    case Qt::TextAlignmentRole:
      if (index.column() == Value || index.column() == Lower || index.column() == Upper)
        return int(Qt::AlignRight | Qt::AlignVCenter);
      return {};
    case Qt::ToolTipRole: {
      QString tip = QStringLiteral("<b>%1</b> [%2]").arg(QString::fromStdString(r->name), unit);
      if (!r->description.empty()) tip += "<br>" + QString::fromStdString(r->description).toHtmlEscaped();
      tip += "<br>" + tr("value: %1").arg(withUnit(r->value, unit));
      tip += "<br>" + tr("model file: %1").arg(withUnit(r->model_value, unit));
      if (r->overridden) tip += " " + tr("(overridden by the project; right click to reset)");
      tip += "<br>" + tr("design bounds: [%1, %2]").arg(QString::number(r->lower, 'g', 6), withUnit(r->upper, unit));
      if (r->design_variable) tip += "<br>" + tr("design variable of the project");
      return tip;
    }
  }
  return {};
}

bool ParameterModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  const session::ParameterRow* r = rowAt(index.row());
  if (!r) return false;
  const session::ParameterRow row = *r;  // refresh() replaces the rows during the edit
  QString error;
  bool ok = false;
  if (role == Qt::CheckStateRole && index.column() == Design) {
    const bool on = value.toInt() == Qt::Checked;
    ok = controller_->setDesignVariable(row.name, on, &error);
  } else if (role == Qt::EditRole && (index.column() == Value || index.column() == Lower || index.column() == Upper)) {
    double v = 0;
    if (!parseNumber(value, &v)) {
      error = tr("%1: \"%2\" is not a number (use a dot for decimals, e.g. 0.25 or 2.5e5) [%3]")
                  .arg(QString::fromStdString(row.name), value.toString(), unitText(row.unit));
    } else if (index.column() == Value) {
      ok = controller_->setParameterValue(row.name, v, &error);
    } else if (index.column() == Lower) {
      ok = controller_->setParameterBounds(row.name, v, row.upper, &error);
    } else {
      ok = controller_->setParameterBounds(row.name, row.lower, v, &error);
    }
  } else {
    return false;
  }
  if (!ok) emit editRejected(error);
  return ok;
}

ParameterTable::ParameterTable(ProjectController* controller, QWidget* parent)
    : QWidget(parent), controller_(controller), model_(new ParameterModel(controller, this)),
      proxy_(new QSortFilterProxyModel(this)), view_(new QTableView(this)), filter_(new QLineEdit(this)),
      error_(new QLabel(this)) {
  proxy_->setSourceModel(model_);
  proxy_->setFilterCaseSensitivity(Qt::CaseInsensitive);
  proxy_->setFilterKeyColumn(-1);
  filter_->setPlaceholderText(tr("Filter parameters (Ctrl+F): name, unit or description"));
  filter_->setClearButtonEnabled(true);
  connect(filter_, &QLineEdit::textChanged, proxy_, &QSortFilterProxyModel::setFilterFixedString);
  view_->setModel(proxy_);
  view_->setSortingEnabled(true);
  view_->sortByColumn(-1, Qt::AscendingOrder);
  view_->setAlternatingRowColors(true);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                         QAbstractItemView::AnyKeyPressed);
  view_->verticalHeader()->setVisible(false);
  view_->verticalHeader()->setDefaultSectionSize(view_->fontMetrics().height() + 8);
  view_->horizontalHeader()->setStretchLastSection(true);
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  view_->setColumnWidth(ParameterModel::Name, 110);
  view_->setColumnWidth(ParameterModel::Value, 80);
  view_->setColumnWidth(ParameterModel::Unit, 60);
  view_->setColumnWidth(ParameterModel::Lower, 70);
  view_->setColumnWidth(ParameterModel::Upper, 70);
  view_->setColumnWidth(ParameterModel::Design, 56);
  view_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(view_, &QWidget::customContextMenuRequested, this, &ParameterTable::contextMenu);
  error_->setWordWrap(true);
  error_->setStyleSheet("QLabel { color: #b00020; }");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_->hide();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(filter_);
  layout->addWidget(view_, 1);
  layout->addWidget(error_);
  auto* find = new QShortcut(QKeySequence::Find, this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
  connect(find, &QShortcut::activated, this, [this] {
    filter_->setFocus();
    filter_->selectAll();
  });
  connect(model_, &ParameterModel::editRejected, this, &ParameterTable::showError);
  // A successful edit (or undo) clears the last refusal.
  connect(controller_, &ProjectController::documentChanged, this, [this] { error_->hide(); error_->clear(); });
}

void ParameterTable::showError(const QString& message) {
  error_->setText(message);
  error_->show();
  emit editRejected(message);
}

QString ParameterTable::errorText() const { return error_->text(); }

void ParameterTable::setFilter(const QString& text) { filter_->setText(text); }

bool ParameterTable::editValue(const QString& name, const QString& text) {
  const int row = model_->rowOf(name);
  if (row < 0) {
    showError(tr("%1: no such parameter").arg(name));
    return false;
  }
  return model_->setData(model_->index(row, ParameterModel::Value), text, Qt::EditRole);
}

void ParameterTable::contextMenu(const QPoint& pos) {
  const QModelIndex index = proxy_->mapToSource(view_->indexAt(pos));
  const session::ParameterRow* r = model_->rowAt(index.row());
  if (!r) return;
  const std::string name = r->name;
  QMenu menu(this);
  QAction* reset = menu.addAction(tr("Reset %1 to the model file's value (%2)")
                                      .arg(QString::fromStdString(name), withUnit(r->model_value, unitText(r->unit))));
  reset->setEnabled(r->overridden);
  QAction* design = menu.addAction(r->design_variable ? tr("Remove from the design variables")
                                                      : tr("Make a design variable"));
  const bool on = !r->design_variable;
  QAction* chosen = menu.exec(view_->viewport()->mapToGlobal(pos));
  QString error;
  bool ok = true;
  if (chosen == reset) ok = controller_->clearParameterValue(name, &error);
  else if (chosen == design) ok = controller_->setDesignVariable(name, on, &error);
  if (!ok) showError(error);
}

}  // namespace camber::gui
