// The sensitivity ranking of a results document (see panels.hpp): maneuver selector, sortable
// table, the ranking bar chart and the sensitivity time histories of the report's builders
// (sensitivityRankingChart, sensitivityHistoryChart), the selected parameter emphasised.
#include <algorithm>
#include <cmath>
#include <limits>

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QScrollBar>
#include <QSignalBlocker>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardItemModel>
#include <QTableView>
#include <QToolTip>
#include <QVBoxLayout>
#include <QtCharts/QBarSet>
#include <QtCharts/QHorizontalBarSeries>
#include <QtCharts/QLineSeries>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"
#include "gui/panels/chart_view.hpp"
#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

namespace ch = camber::charts;

namespace {

constexpr int kSortRole = Qt::UserRole + 1;
enum Column { Rank, Parameter, Unit, Normalised, Raw, Coordinate, Time, Columns };

double numberOr(const Json& j, std::string_view key) {
  auto v = ch::number(j, key);
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}

QStandardItem* textItem(const QString& text, const QVariant& sort) {
  auto* it = new QStandardItem(text);
  it->setData(sort, kSortRole);
  it->setEditable(false);
  return it;
}

QStandardItem* numberItem(double v, int digits = 4) {
  auto* it = textItem(num(v, digits), std::isfinite(v) ? QVariant(v) : QVariant(-std::numeric_limits<double>::infinity()));
  it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return it;
}

}  // namespace

struct SensitivityPanel::State {
  Json results;
  const Json* study = nullptr;  // into results
  int maneuver = 0;
  QString selected;
  std::vector<QString> barNames;  // bar index -> parameter (the builder's order)
  bool filling = false;

  QComboBox* maneuverBox = nullptr;
  QSpinBox* topBox = nullptr;
  QStandardItemModel* model = nullptr;
  QSortFilterProxyModel* proxy = nullptr;
  QTableView* table = nullptr;
  ChartView* ranking = nullptr;
  ChartView* history = nullptr;
  QComboBox* channelBox = nullptr;
  QLabel* note = nullptr;
  QSplitter* split = nullptr;
  bool splitMoved = false;  // by the user: then the table keeps the width given

  const Json* maneuverJson() const {
    const Json* ms = study ? ch::arrayMember(*study, "maneuvers") : nullptr;
    return ms && maneuver >= 0 && static_cast<size_t>(maneuver) < ms->size() && (*ms)[static_cast<size_t>(maneuver)].is_object()
               ? &(*ms)[static_cast<size_t>(maneuver)]
               : nullptr;
  }
  const Json* rankingJson() const {
    const Json* m = maneuverJson();
    return m ? ch::arrayMember(*m, "ranking") : nullptr;
  }
  const Json* historiesJson() const {
    const Json* m = maneuverJson();
    return m ? ch::arrayMember(*m, "histories") : nullptr;
  }
  QStringList historyChannels(const QString& parameter = QString()) const {
    QStringList out;
    if (const Json* hs = historiesJson())
      for (const Json& h : *hs) {
        const QString c = qstr(ch::text(h, "channel"));
        if (!parameter.isEmpty() && qstr(ch::text(h, "parameter")) != parameter) continue;
        if (!out.contains(c)) out << c;
      }
    return out;
  }
  QStringList historyParameters() const {
    QStringList out;
    if (const Json* hs = historiesJson())
      for (const Json& h : *hs) {
        const QString p = qstr(ch::text(h, "parameter"));
        if (!out.contains(p)) out << p;
      }
    return out;
  }
  QString rowTooltip(const Json& e) const {
    const QString unit = unitText(ch::text(e, "unit"));
    const QString yu = unitText(ch::text(e, "channel_unit", "m or rad"));
    return QObject::tr("%1 [%2]\nlargest normalised sensitivity max |∂y/∂x| = %3 (%7)\n"
                       "of %4 at t = %5 s\nraw ∂y/∂b = %6 (%7) per %2")
        .arg(qstr(ch::text(e, "name")), unit, num(numberOr(e, "normalised")), qstr(ch::text(e, "coordinate", "—")),
             num(numberOr(e, "time")), num(numberOr(e, "raw")), yu);
  }
};

SensitivityPanel::SensitivityPanel(QWidget* parent) : QWidget(parent), s_(std::make_unique<State>()) {
  auto* top = new QHBoxLayout;
  auto* mLabel = new QLabel(tr("&Maneuver:"));
  s_->maneuverBox = new QComboBox;
  s_->maneuverBox->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  mLabel->setBuddy(s_->maneuverBox);
  auto* tLabel = new QLabel(tr("&Bars:"));
  s_->topBox = new QSpinBox;
  s_->topBox->setRange(1, 100);
  s_->topBox->setValue(10);
  s_->topBox->setPrefix(tr("top "));
  s_->topBox->setToolTip(tr("Parameters in the bar chart"));
  tLabel->setBuddy(s_->topBox);
  top->addWidget(mLabel);
  top->addWidget(s_->maneuverBox);
  top->addSpacing(16);
  top->addWidget(tLabel);
  top->addWidget(s_->topBox);
  top->addStretch(1);

  s_->model = new QStandardItemModel(0, Columns, this);
  s_->model->setHorizontalHeaderLabels({tr("#"), tr("parameter"), tr("unit"), tr("max |∂q/∂x|\n[m or rad]"),
                                        tr("raw ∂q/∂b\n[(m or rad)/unit]"), tr("coordinate"), tr("at t\n[s]")});
  const QString tips[Columns] = {
      tr("Rank in the study (largest normalised sensitivity first)"), tr("Design parameter"),
      tr("Unit of the parameter"),
      tr("Largest normalised sensitivity over the run: max |∂q/∂x| with x the normalised parameter [m or rad]"),
      tr("The same derivative with respect to the parameter in its unit: ∂q/∂b [(m or rad) per unit of b]"),
      tr("The coordinate q where the largest sensitivity occurs"), tr("The time of the largest sensitivity [s]")};
  for (int c = 0; c < Columns; ++c) s_->model->setHeaderData(c, Qt::Horizontal, tips[c], Qt::ToolTipRole);
  s_->proxy = new QSortFilterProxyModel(this);
  s_->proxy->setSourceModel(s_->model);
  s_->proxy->setSortRole(kSortRole);
  s_->table = new QTableView;
  s_->table->setModel(s_->proxy);
  s_->table->setSortingEnabled(true);
  s_->table->sortByColumn(Rank, Qt::AscendingOrder);
  s_->table->setSelectionBehavior(QAbstractItemView::SelectRows);
  s_->table->setSelectionMode(QAbstractItemView::SingleSelection);
  s_->table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  s_->table->setAlternatingRowColors(true);
  s_->table->verticalHeader()->hide();
  s_->table->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  s_->table->verticalHeader()->setDefaultSectionSize(s_->table->fontMetrics().height() + 8);
  s_->table->setWordWrap(false);
  s_->table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  s_->table->horizontalHeader()->setStretchLastSection(true);
  s_->table->setAccessibleName(tr("Sensitivity ranking table"));

  s_->ranking = new ChartView;
  s_->ranking->setZoomable(false);
  s_->ranking->exportName = QStringLiteral("sensitivity-ranking");
  s_->ranking->setAccessibleName(tr("Sensitivity ranking chart"));
  s_->ranking->csvExporter = [this](const QString& path, QString* error) { return exportCsv(path, error); };
  s_->history = new ChartView;
  s_->history->exportName = QStringLiteral("sensitivity-history");
  s_->history->setAccessibleName(tr("Sensitivity time histories"));
  s_->channelBox = new QComboBox;
  s_->channelBox->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  auto* cLabel = new QLabel(tr("C&hannel:"));
  cLabel->setBuddy(s_->channelBox);
  s_->note = new QLabel;
  s_->note->setWordWrap(true);
  s_->history->csvExporter = [this](const QString& path, QString* error) {
    const Json* hs = s_->historiesJson();
    const QString channel = s_->channelBox->currentText();
    std::vector<const Json*> lines;
    if (hs)
      for (const Json& h : *hs)
        if (qstr(ch::text(h, "channel")) == channel && ch::numbers(h, "t").size() == ch::numbers(h, "values").size())
          lines.push_back(&h);
    if (lines.empty()) return fail(error, tr("no history shown"));
    QStringList header{QStringLiteral("t [s]")};
    for (const Json* h : lines)
      header << qstr(ch::text(*h, "parameter")) + ": ∂(" + channel + ")/∂x [" + unitText(ch::text(*h, "unit")) + "]";
    QString out = csvLine(header);
    const std::vector<double> t = ch::numbers(*lines.front(), "t");
    std::vector<std::vector<double>> v;
    for (const Json* h : lines) v.push_back(ch::numbers(*h, "values"));
    for (size_t i = 0; i < t.size(); ++i) {
      QStringList row{csvNumber(t[i])};
      for (const auto& col : v) row << (i < col.size() ? csvNumber(col[i]) : QString());
      out += csvLine(row);
    }
    return writeAtomically(path, out.toUtf8(), error);
  };

  // Hover on the histories: every line's value at that time.
  connect(s_->history, &ChartView::hovered, this, [this](QPointF p, QPoint vp) {
    QChart* chart = s_->history->chart();
    if (!s_->history->hasContent() || !chart->plotArea().contains(p)) {
      QToolTip::hideText();
      return;
    }
    const double t = s_->history->valueAt(p).x();
    QString unit;
    if (const Json* hs = s_->historiesJson())
      for (const Json& h : *hs)
        if (qstr(ch::text(h, "channel")) == s_->channelBox->currentText()) unit = unitText(ch::text(h, "unit"));
    QStringList lines{tr("t = %1 s").arg(num(t, 4))};
    for (QAbstractSeries* a : chart->series())
      if (auto* line = qobject_cast<QLineSeries*>(a)) {
        const QList<QPointF> pts = line->points();
        auto it = std::lower_bound(pts.begin(), pts.end(), t, [](const QPointF& q, double x) { return q.x() < x; });
        if (it == pts.end() || (it == pts.begin() && it->x() > t)) continue;
        double v = it->y();
        if (it != pts.begin() && it->x() > t) {
          const QPointF& q0 = *(it - 1);
          v = q0.y() + (t - q0.x()) / (it->x() - q0.x()) * (it->y() - q0.y());
        }
        lines << tr("%1: %2 %3").arg(line->name(), num(v, 4), unit);
      }
    QToolTip::showText(s_->history->viewport()->mapToGlobal(vp), lines.join(QLatin1Char('\n')), s_->history->viewport());
  });
  connect(s_->history, &ChartView::hoverLeft, this, [] { QToolTip::hideText(); });

  auto* historyBox = new QWidget;
  auto* hv = new QVBoxLayout(historyBox);
  hv->setContentsMargins(0, 0, 0, 0);
  auto* hrow = new QHBoxLayout;
  hrow->addWidget(cLabel);
  hrow->addWidget(s_->channelBox);
  hrow->addWidget(s_->note, 1);
  hv->addLayout(hrow);
  hv->addWidget(s_->history, 1);
  auto* charts = new QSplitter(Qt::Vertical);
  charts->addWidget(s_->ranking);
  charts->addWidget(historyBox);
  auto* split = s_->split = new QSplitter(Qt::Horizontal);
  split->addWidget(s_->table);
  split->addWidget(charts);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setSizes({640, 760});
  charts->setSizes({330, 470});
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(top);
  layout->addWidget(split, 1);

  connect(split, &QSplitter::splitterMoved, this, [this] { s_->splitMoved = true; });
  // The table as wide as its columns (within half the panel), the charts the rest.
  onResize(this, [this](QSize) {
    if (s_->splitMoved || s_->split->count() < 2) return;
    QTableView* t = s_->table;
    const int want = t->horizontalHeader()->length() + 2 * t->frameWidth() + t->verticalScrollBar()->sizeHint().width() + 2;
    const int total = s_->split->width();
    if (total <= 0) return;
    const int left = std::min(want, total / 2);
    s_->split->setSizes({left, total - left});
  });
  connect(s_->maneuverBox, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (!s_->filling && i >= 0) setManeuver(i);
  });
  connect(s_->topBox, &QSpinBox::valueChanged, this, [this] { rebuildRanking(); });
  connect(s_->channelBox, &QComboBox::currentIndexChanged, this, [this] {
    if (!s_->filling) rebuildHistory();
  });
  connect(s_->table->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& cur) {
            if (s_->filling || !cur.isValid()) return;
            setSelection(s_->proxy->index(cur.row(), Parameter).data().toString(), true);
          });
  setFocusProxy(s_->table);
  clear();
}

SensitivityPanel::~SensitivityPanel() = default;

void SensitivityPanel::setResults(const nlohmann::json& results) {
  s_->results = results;
  s_->study = nullptr;
  const auto studies = ch::studiesOfKind(s_->results, "sensitivity");
  if (!studies.empty()) s_->study = studies.front().study;
  s_->filling = true;
  s_->maneuverBox->clear();
  if (const Json* ms = s_->study ? ch::arrayMember(*s_->study, "maneuvers") : nullptr)
    for (size_t m = 0; m < ms->size(); ++m)
      s_->maneuverBox->addItem(qstr(ch::text((*ms)[m], "maneuver", "maneuver " + std::to_string(m + 1))));
  s_->filling = false;
  s_->maneuverBox->setEnabled(s_->maneuverBox->count() > 1);
  setManeuver(0);
}

void SensitivityPanel::clear() { setResults(Json::object()); }

int SensitivityPanel::maneuverCount() const { return s_->maneuverBox->count(); }

void SensitivityPanel::setManeuver(int index) {
  if (index < 0 || (index >= maneuverCount() && maneuverCount() > 0)) return;
  s_->maneuver = maneuverCount() > 0 ? index : 0;
  {
    const QSignalBlocker block(s_->maneuverBox);
    s_->maneuverBox->setCurrentIndex(index);
  }
  fillTable();
  // The parameter stays selected when the new maneuver ranks it too.
  const QString keep = s_->selected;
  s_->selected.clear();
  s_->filling = true;
  s_->channelBox->clear();
  s_->channelBox->addItems(s_->historyChannels());
  s_->filling = false;
  s_->channelBox->setEnabled(s_->channelBox->count() > 1);
  if (!keep.isEmpty()) {
    for (int r = 0; r < rowCount(); ++r)
      if (parameterAt(r) == keep) {
        s_->selected = keep;
        s_->filling = true;
        s_->table->selectRow(r);
        s_->filling = false;
      }
  }
  rebuildRanking();
  rebuildHistory();
}

int SensitivityPanel::rowCount() const { return s_->proxy->rowCount(); }

QString SensitivityPanel::parameterAt(int row) const {
  if (row < 0 || row >= rowCount()) return QString();
  return s_->proxy->index(row, Parameter).data().toString();
}

QString SensitivityPanel::selectedParameter() const { return s_->selected; }

void SensitivityPanel::selectParameter(const QString& name) { setSelection(name, false); }

QChartView* SensitivityPanel::rankingView() const { return s_->ranking; }
QChartView* SensitivityPanel::historyView() const { return s_->history; }

void SensitivityPanel::fillTable() {
  s_->filling = true;
  s_->model->removeRows(0, s_->model->rowCount());
  // The value columns' headers name what this ranking ranks on (a channel and its unit, or
  // joint coordinates).
  const ch::RankedQuantity rq = s_->rankingJson() ? ch::rankedQuantity(*s_->rankingJson()) : ch::RankedQuantity{"q", "", "m or rad"};
  const QString y = qstr(rq.symbol), u = unitText(rq.unit);
  s_->model->setHeaderData(Normalised, Qt::Horizontal, tr("max |∂%1/∂x|\n[%2]").arg(y, u));
  s_->model->setHeaderData(Raw, Qt::Horizontal, tr("raw ∂%1/∂b\n[(%2)/unit]").arg(y, u));
  s_->model->setHeaderData(Coordinate, Qt::Horizontal, rq.symbol == "q" ? tr("coordinate") : tr("channel"));
  if (const Json* ranking = s_->rankingJson())
    for (size_t i = 0; i < ranking->size(); ++i) {
      const Json& e = (*ranking)[i];
      if (!e.is_object()) continue;
      std::string fallback = "#";
      fallback += std::to_string(i + 1);
      const QString name = qstr(ch::text(e, "name", fallback));
      QList<QStandardItem*> row;
      auto* rank = textItem(QString::number(i + 1), static_cast<int>(i + 1));
      rank->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      row << rank << textItem(name, name.toLower()) << textItem(unitText(ch::text(e, "unit")), qstr(ch::text(e, "unit")))
          << numberItem(numberOr(e, "normalised")) << numberItem(numberOr(e, "raw"))
          << textItem(qstr(ch::text(e, "coordinate", "—")), qstr(ch::text(e, "coordinate")))
          << numberItem(numberOr(e, "time"));
      const QString tip = s_->rowTooltip(e);
      for (QStandardItem* it : row) it->setToolTip(tip);
      s_->model->appendRow(row);
    }
  s_->filling = false;
}

void SensitivityPanel::rebuildRanking() {
  s_->barNames.clear();
  const size_t top = static_cast<size_t>(s_->topBox->value());
  QChart* chart = s_->study ? ch::sensitivityRankingChart(*s_->study, static_cast<size_t>(s_->maneuver), top) : nullptr;
  if (!chart) {
    s_->ranking->showChart(nullptr, s_->study ? tr("This maneuver has no sensitivity ranking.")
                                              : tr("No sensitivity study: run one to see the ranking here."));
    return;
  }
  // The builder's bar order: finite values by |normalised|, largest first, then reversed
  // (a horizontal bar axis lists its first category at the bottom).
  struct Entry {
    QString name;
    double value;
  };
  std::vector<Entry> entries;
  if (const Json* ranking = s_->rankingJson())
    for (size_t i = 0; i < ranking->size(); ++i) {
      auto v = ch::number((*ranking)[i], "normalised");
      if (!v || !std::isfinite(*v)) continue;
      std::string fallback = "#";
      fallback += std::to_string(i + 1);
      entries.push_back({qstr(ch::text((*ranking)[i], "name", fallback)), std::abs(*v)});
    }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.value > b.value; });
  entries.resize(std::min(entries.size(), top));
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) s_->barNames.push_back(it->name);

  for (QAbstractSeries* s : chart->series())
    if (auto* bars = qobject_cast<QHorizontalBarSeries*>(s))
      for (QBarSet* set : bars->barSets()) {
        set->setSelectedColor(QColor::fromRgba(ch::palette::nondominated));
        for (size_t i = 0; i < s_->barNames.size(); ++i)
          if (s_->barNames[i] == s_->selected) set->selectBar(static_cast<int>(i));
        connect(set, &QBarSet::clicked, this, [this](int index) {
          if (index >= 0 && static_cast<size_t>(index) < s_->barNames.size()) selectParameter(s_->barNames[static_cast<size_t>(index)]);
        });
        connect(set, &QBarSet::hovered, this, [this](bool on, int index) {
          const Json* ranking = s_->rankingJson();
          if (!on || !ranking || index < 0 || static_cast<size_t>(index) >= s_->barNames.size()) {
            QToolTip::hideText();
            return;
          }
          for (const Json& e : *ranking)
            if (qstr(ch::text(e, "name")) == s_->barNames[static_cast<size_t>(index)]) {
              QToolTip::showText(QCursor::pos(), s_->rowTooltip(e) + tr("\nclick: show its time histories"), s_->ranking);
              return;
            }
        });
      }
  s_->ranking->showChart(chart);
}

void SensitivityPanel::rebuildHistory() {
  const QString sel = s_->selected;
  // A parameter with histories, but not on the shown channel: show one of its channels.
  const QStringList own = sel.isEmpty() ? QStringList() : s_->historyChannels(sel);
  if (!own.isEmpty() && !own.contains(s_->channelBox->currentText())) {
    s_->filling = true;
    s_->channelBox->setCurrentIndex(s_->channelBox->findText(own.front()));
    s_->filling = false;
  }
  const QString channel = s_->channelBox->currentText();
  QChart* chart = s_->study && !channel.isNull()
                      ? ch::sensitivityHistoryChart(*s_->study, static_cast<size_t>(s_->maneuver), channel.toStdString())
                      : nullptr;
  if (!chart) {
    s_->note->setText(QString());
    s_->history->showChart(nullptr, s_->study ? tr("No sensitivity time histories stored for this maneuver.")
                                              : tr("No sensitivity study."));
    return;
  }
  const QStringList params = s_->historyParameters();
  if (sel.isEmpty())
    s_->note->setText(tr("Select a parameter (table or bar) to emphasise its history."));
  else if (own.isEmpty())
    s_->note->setText(tr("No time history of %1 stored: the study keeps those of its top %2 parameters (%3).")
                          .arg(sel)
                          .arg(params.size())
                          .arg(params.join(", ")));
  else
    s_->note->setText(tr("%1: normalised sensitivity of %2").arg(sel, channel));
  if (!sel.isEmpty()) {
    // The selected parameter drawn wide, on top; the others lighter.
    QLineSeries* chosen = nullptr;
    for (QAbstractSeries* s : chart->series())
      if (auto* line = qobject_cast<QLineSeries*>(s)) {
        QPen pen = line->pen();
        if (line->name() == sel) {
          pen.setWidthF(4.0);
          chosen = line;
        } else if (!own.isEmpty()) {
          QColor c = pen.color();
          c.setAlpha(110);
          pen.setColor(c);
          pen.setWidthF(1.6);
        }
        line->setPen(pen);
      }
    if (chosen) {
      const auto axes = chosen->attachedAxes();
      chart->removeSeries(chosen);
      chart->addSeries(chosen);
      for (QAbstractAxis* a : axes) chosen->attachAxis(a);
    }
  }
  s_->history->showChart(chart);
}

void SensitivityPanel::setSelection(const QString& name, bool fromTable) {
  if (name.isEmpty() || name == s_->selected) return;
  int row = -1;
  for (int r = 0; r < rowCount(); ++r)
    if (parameterAt(r) == name) row = r;
  if (row < 0) return;  // not ranked for this maneuver
  s_->selected = name;
  if (!fromTable) {
    s_->filling = true;
    s_->table->selectRow(row);
    s_->table->scrollTo(s_->proxy->index(row, 0));
    s_->filling = false;
  }
  for (QAbstractSeries* s : s_->ranking->chart()->series())
    if (auto* bars = qobject_cast<QHorizontalBarSeries*>(s))
      for (QBarSet* set : bars->barSets()) {
        set->deselectAllBars();
        for (size_t i = 0; i < s_->barNames.size(); ++i)
          if (s_->barNames[i] == name) set->selectBar(static_cast<int>(i));
      }
  rebuildHistory();
  emit parameterSelected(name);
}

bool SensitivityPanel::exportCsv(const QString& path, QString* error) const {
  if (rowCount() == 0) return fail(error, tr("no ranking shown"));
  QStringList header;
  for (int c = 0; c < Columns; ++c)
    header << s_->model->headerData(c, Qt::Horizontal).toString().replace(QLatin1Char('\n'), QLatin1Char(' '));
  header[Rank] = QStringLiteral("rank");
  QString out = csvLine(header);
  for (int r = 0; r < rowCount(); ++r) {
    QStringList row;
    for (int c = 0; c < Columns; ++c) {
      const QVariant v = s_->proxy->index(r, c).data(kSortRole);
      if (c == Normalised || c == Raw || c == Time) {
        const double d = v.toDouble();
        row << csvNumber(d);
      } else {
        row << s_->proxy->index(r, c).data().toString();
      }
    }
    out += csvLine(row);
  }
  return writeAtomically(path, out.toUtf8(), error);
}

}  // namespace camber::panels
