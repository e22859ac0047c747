// Time histories of runs (see panels.hpp): channel tree, chart of the checked channels of every
// run, time cursor, CSV export.
//
// The chart is drawn with the look and factories of gui/charts/style.hpp (the report's
// timeHistoryChart reads results["runs"]; the runs here are engine results, any channel, several
// units), so a time history in the window looks like one in the report.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <QGraphicsLineItem>
#include <QGraphicsSimpleTextItem>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QShortcut>
#include <QSplitter>
#include <QToolTip>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QtCharts/QLegend>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"
#include "gui/panels/chart_view.hpp"
#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

namespace ch = camber::charts;

namespace {

// Where a channel sits in the tree and what it is, from its name (docs/model-format.md).
struct ChannelMeta {
  QString name, unit, group, sub, description;
};

const char* const kGroupOrder[] = {"Vehicle", "Tires", "Joints", "Bodies", "Forces", "Energy, momentum, checks"};

QString vehicleDescription(const QString& what) {
  static const std::map<QString, QString> d = {
      {"speed", "forward speed v"},        {"ax", "longitudinal acceleration a_x"}, {"ay", "lateral acceleration a_y"},
      {"az", "vertical acceleration a_z"}, {"roll", "roll angle φ"},                {"pitch", "pitch angle θ"},
      {"yaw", "yaw angle ψ"},              {"yaw_rate", "yaw rate r"},              {"sideslip", "sideslip angle β"}};
  auto it = d.find(what);
  return it == d.end() ? what : it->second;
}

QString tireDescription(const QString& what) {
  static const std::map<QString, QString> d = {
      {"fx", "longitudinal force F_x"}, {"fy", "lateral force F_y"},     {"fz", "vertical load F_z"},
      {"mz", "aligning moment M_z"},    {"slip", "longitudinal slip κ"}, {"alpha", "slip angle α"},
      {"camber", "camber angle γ"},     {"grip", "friction utilisation (grip)"}};
  auto it = d.find(what);
  return it == d.end() ? what : it->second;
}

ChannelMeta describe(const std::string& name, const std::string& unit) {
  ChannelMeta m;
  m.name = qstr(name);
  m.unit = unitText(unit);
  const QStringList parts = m.name.split(QLatin1Char('.'));
  const QString head = parts.front(), last = parts.back();
  const QString middle = parts.size() > 2 ? parts.mid(1, parts.size() - 2).join(QLatin1Char('.')) : QString();
  if (head == "vehicle") {
    m.group = "Vehicle";
    m.description = vehicleDescription(parts.mid(1).join(QLatin1Char('.')));
  } else if (head == "tire") {
    m.group = "Tires";
    m.sub = middle;
    m.description = "tire " + middle + " " + tireDescription(last);
  } else if (head == "steer") {
    m.group = "Tires";
    m.sub = parts.mid(1).join(QLatin1Char('.'));
    m.description = "tire " + m.sub + " steering angle";
  } else if (head == "q" || head == "qd") {
    m.group = "Joints";
    m.sub = middle;
    m.description = middle + " " + last + (head == "q" ? "" : " velocity");
  } else if (head == "pos") {
    m.group = "Bodies";
    m.sub = middle;
    m.description = middle + " centre of mass " + last;
  } else if (head == "force") {
    m.group = "Forces";
    m.sub = middle;
    m.description = middle + (last == "length" ? " length (or angle)" : " force (or torque)");
  } else if (head == "momentum" || head == "energy" || head == "residual") {
    m.group = kGroupOrder[5];
    m.description = head == "energy"     ? last + " energy"
                    : head == "residual" ? QStringLiteral("position constraint residual |Φ|")
                                         : parts.mid(1).join(QLatin1Char(' ')) + " momentum";
  } else {
    m.group = parts.size() > 1 ? head.left(1).toUpper() + head.mid(1) : QStringLiteral("Other");
    m.sub = middle;
    m.description = m.name;
  }
  return m;
}

int groupRank(const QString& g) {
  for (int i = 0; i < 6; ++i)
    if (g == kGroupOrder[i]) return i;
  return 6;
}

// Linear interpolation of (t, v) at time x; NaN outside [t0, tn].
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (t.empty() || t.size() != v.size() || !(x >= t.front()) || !(x <= t.back())) return qQNaN();
  auto it = std::lower_bound(t.begin(), t.end(), x);
  const size_t i = static_cast<size_t>(it - t.begin());
  if (i == 0) return v[0];
  const double t0 = t[i - 1], t1 = t[i];
  if (!(t1 > t0)) return v[i];
  const double w = (x - t0) / (t1 - t0);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

const Qt::PenStyle kRunStyles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine, Qt::DashDotDotLine,
                                   Qt::SolidLine};

constexpr int kNameRole = Qt::UserRole + 1;

// The Down key in the filter line moves to the tree (its first visible channel when none is current).
class DownToTree : public QObject {
 public:
  DownToTree(QTreeWidget* tree, QObject* parent) : QObject(parent), tree_(tree) {}
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Down) {
      if (!tree_->currentItem() || tree_->currentItem()->isHidden())
        for (QTreeWidgetItemIterator it(tree_, QTreeWidgetItemIterator::NotHidden); *it; ++it)
          if ((*it)->childCount() == 0) {
            tree_->setCurrentItem(*it);
            break;
          }
      tree_->setFocus(Qt::TabFocusReason);
      return true;
    }
    return QObject::eventFilter(watched, event);
  }

 private:
  QTreeWidget* tree_;
};

}  // namespace

struct TimeHistoryPanel::State {
  struct RunEntry {
    QString label;
    RunPtr run;
  };
  // One drawn line: a channel of a run.
  struct Shown {
    size_t run = 0;
    const ChannelMeta* meta = nullptr;
    const Channel* time = nullptr;
    const Channel* values = nullptr;
    QLineSeries* series = nullptr;
  };
  std::vector<RunEntry> runs;
  QStringList wanted;                // channels asked for, in order (unknown ones kept for later runs)
  std::vector<ChannelMeta> catalog;  // every channel of the runs, in first-seen order
  std::map<QString, size_t> index;   // name -> catalog entry
  std::vector<Shown> shown;
  double cursor = 0.0;
  double tlo = 0.0, thi = 0.0;  // time span of the runs
  double dt = 0.01;             // output interval of the first run (cursor keys)
  bool updatingTree = false;

  QLineEdit* filter = nullptr;
  QTreeWidget* tree = nullptr;
  ChartView* view = nullptr;
  QLabel* readout = nullptr;
  QValueAxis* timeAxis = nullptr;
  QGraphicsLineItem* cursorLine = nullptr;
  QGraphicsSimpleTextItem* cursorText = nullptr;

  const Channel* timeOf(size_t r) const {
    const auto& chs = runs[r].run->result.channels;
    if (chs.empty()) return nullptr;
    return &chs.front();
  }
  const Channel* channelOf(size_t r, const QString& name) const {
    const Channel* t = timeOf(r);
    const Channel* c = runs[r].run->result.find(name.toStdString());
    if (!t || !c || c == t || c->values.size() != t->values.size()) return nullptr;
    return c;
  }
  QStringList shownChannels() const {
    QStringList out;
    for (const QString& n : wanted)
      if (index.count(n) && !out.contains(n)) out << n;
    return out;
  }
  // The lines to draw (and export), channel by channel, runs in order under each.
  std::vector<Shown> enumerate() const {
    std::vector<Shown> out;
    for (const QString& name : shownChannels())
      for (size_t r = 0; r < runs.size(); ++r)
        if (const Channel* c = channelOf(r, name)) out.push_back({r, &catalog[index.at(name)], timeOf(r), c, nullptr});
    return out;
  }
  // "label: channel", the CSV's column (with the unit).
  QString seriesName(const Shown& s) const { return runs[s.run].label + QStringLiteral(": ") + s.meta->name; }
  // What the legend and the readout say: the run's label alone when one channel is drawn (the
  // title and axis name it), with the maneuver when runs of several are drawn together.
  QString displayName(const Shown& s) const {
    QString label = runs[s.run].label;
    if (!oneManeuver()) label += " (" + qstr(runs[s.run].run->maneuver) + ")";
    return singleChannel ? label : label + QStringLiteral(": ") + s.meta->name;
  }
  bool oneManeuver() const {
    for (const auto& r : runs)
      if (r.run->maneuver != runs.front().run->maneuver) return false;
    return true;
  }
  bool singleChannel = false;  // of the chart shown
};

TimeHistoryPanel::TimeHistoryPanel(QWidget* parent) : QWidget(parent), s_(std::make_unique<State>()) {
  auto* left = new QWidget;
  auto* lv = new QVBoxLayout(left);
  lv->setContentsMargins(0, 0, 0, 0);
  auto* label = new QLabel(tr("&Channels"));
  s_->filter = new QLineEdit;
  s_->filter->setPlaceholderText(tr("Filter channels (Ctrl+F), e.g. tire fz"));
  s_->filter->setClearButtonEnabled(true);
  s_->filter->setToolTip(tr("Shows the channels whose name, description or unit contain every word typed "
                            "(case-insensitive). Down arrow: to the tree."));
  label->setBuddy(s_->filter);
  s_->tree = new QTreeWidget;
  s_->tree->setColumnCount(2);
  s_->tree->setHeaderLabels({tr("channel"), tr("unit")});
  s_->tree->setUniformRowHeights(true);
  s_->tree->setAlternatingRowColors(true);
  s_->tree->header()->setStretchLastSection(false);
  s_->tree->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  s_->tree->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  s_->tree->setToolTip(tr("Check a channel (Space) to plot it for every run."));
  auto* clear = new QPushButton(tr("&Uncheck all"));
  lv->addWidget(label);
  lv->addWidget(s_->filter);
  lv->addWidget(s_->tree, 1);
  lv->addWidget(clear);

  auto* right = new QWidget;
  auto* rv = new QVBoxLayout(right);
  rv->setContentsMargins(0, 0, 0, 0);
  s_->view = new ChartView;
  s_->view->exportName = QStringLiteral("time-history");
  s_->view->setAccessibleName(tr("Time history chart"));
  s_->readout = new QLabel;
  s_->readout->setWordWrap(true);
  s_->readout->setTextInteractionFlags(Qt::TextSelectableByMouse);
  s_->readout->setTextFormat(Qt::RichText);
  s_->readout->setToolTip(tr("The shown channels at the time cursor (click or drag in the chart; Shift+Left/Right "
                             "moves it by one sample, Ctrl+Shift by ten)."));
  rv->addWidget(s_->view, 1);
  rv->addWidget(s_->readout);

  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setSizes({280, 900});
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(split);

  connect(s_->filter, &QLineEdit::textChanged, this, [this] { applyFilter(); });
  s_->filter->installEventFilter(new DownToTree(s_->tree, s_->filter));
  connect(s_->filter, &QLineEdit::returnPressed, this, [this] {
    // Enter in the filter: to the first visible channel.
    for (QTreeWidgetItemIterator it(s_->tree, QTreeWidgetItemIterator::NotHidden); *it; ++it)
      if ((*it)->childCount() == 0) {
        s_->tree->setCurrentItem(*it);
        s_->tree->setFocus();
        break;
      }
  });
  auto* find = new QShortcut(QKeySequence::Find, this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
  connect(find, &QShortcut::activated, this, [this] {
    s_->filter->setFocus();
    s_->filter->selectAll();
  });
  connect(clear, &QPushButton::clicked, this, [this] { setChannels({}); });
  connect(s_->tree, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item, int) {
    if (s_->updatingTree) return;
    const QString name = item->data(0, kNameRole).toString();
    if (name.isEmpty()) return;
    const bool on = item->checkState(0) == Qt::Checked;
    if (on && !s_->wanted.contains(name)) s_->wanted << name;
    if (!on) s_->wanted.removeAll(name);
    rebuildChart();
  });

  ChartView* v = s_->view;
  v->csvExporter = [this](const QString& path, QString* error) { return exportCsv(path, error); };
  v->grabPress = [this](QPointF p) {
    if (!s_->cursorLine || !s_->cursorLine->isVisible()) return false;
    const QLineF l = s_->cursorLine->line();
    return std::abs(p.x() - l.x1()) <= 6 && p.y() >= l.y1() - 2 && p.y() <= l.y2() + 2;
  };
  auto timeAt = [this](QPointF p) {
    if (!s_->timeAxis || !s_->view->hasContent()) return qQNaN();
    const QRectF r = s_->view->chart()->plotArea();
    if (r.width() <= 0) return qQNaN();
    const double t = s_->timeAxis->min() + (p.x() - r.left()) / r.width() * (s_->timeAxis->max() - s_->timeAxis->min());
    return std::clamp(t, s_->tlo, s_->thi);
  };
  connect(v, &ChartView::clicked, this, [this, timeAt](QPointF p) { moveCursorByUser(timeAt(p)); });
  connect(v, &ChartView::dragged, this, [this, timeAt](QPointF p) { moveCursorByUser(timeAt(p)); });
  connect(v, &ChartView::hovered, this, [this, timeAt](QPointF p, QPoint vp) {
    if (s_->shown.empty() || !s_->view->chart()->plotArea().contains(p)) {
      QToolTip::hideText();
      return;
    }
    const double t = timeAt(p);
    QStringList lines{tr("t = %1 s").arg(num(t, 5))};
    if (s_->singleChannel) lines.front() += ": " + s_->shown.front().meta->name;
    size_t n = 0;
    for (const State::Shown& s : s_->shown) {
      if (++n > 12) {
        lines << tr("… %1 more").arg(s_->shown.size() - 12);
        break;
      }
      lines << s_->displayName(s) + QStringLiteral(" = ") + num(interpolate(s.time->values, s.values->values, t), 5) +
                   QLatin1Char(' ') + s.meta->unit;
    }
    QToolTip::showText(s_->view->viewport()->mapToGlobal(vp), lines.join(QLatin1Char('\n')), s_->view->viewport());
  });
  connect(v, &ChartView::hoverLeft, this, [] { QToolTip::hideText(); });
  v->keyHook = [this](QKeyEvent* e) {
    if (!(e->modifiers() & Qt::ShiftModifier) || (e->key() != Qt::Key_Left && e->key() != Qt::Key_Right)) return false;
    if (s_->runs.empty()) return false;
    const double step = (e->modifiers() & Qt::ControlModifier ? 10 : 1) * s_->dt;
    moveCursorByUser(std::clamp(s_->cursor + (e->key() == Qt::Key_Left ? -step : step), s_->tlo, s_->thi));
    return true;
  };
  setFocusProxy(s_->tree);
  rebuildChart();
}

TimeHistoryPanel::~TimeHistoryPanel() = default;

void TimeHistoryPanel::addRun(const QString& label, RunPtr run) {
  if (!run || run->result.channels.empty()) return;
  auto& runs = s_->runs;
  runs.erase(std::remove_if(runs.begin(), runs.end(), [&](const State::RunEntry& e) { return e.label == label; }),
             runs.end());
  runs.push_back({label, std::move(run)});
  while (static_cast<int>(runs.size()) > maxRuns()) runs.erase(runs.begin());

  // The catalog: every channel of the runs kept, first-seen order.
  s_->catalog.clear();
  s_->index.clear();
  s_->tlo = std::numeric_limits<double>::infinity();
  s_->thi = -s_->tlo;
  for (size_t r = 0; r < runs.size(); ++r) {
    const auto& chs = runs[r].run->result.channels;
    const std::vector<double>& t = chs.front().values;
    for (double x : t)
      if (std::isfinite(x)) {
        s_->tlo = std::min(s_->tlo, x);
        s_->thi = std::max(s_->thi, x);
      }
    for (size_t k = 1; k < chs.size(); ++k) {
      const QString n = qstr(chs[k].name);
      if (s_->index.count(n) || chs[k].values.size() != t.size()) continue;
      s_->index[n] = s_->catalog.size();
      s_->catalog.push_back(describe(chs[k].name, chs[k].unit));
    }
  }
  if (!(s_->tlo <= s_->thi)) s_->tlo = s_->thi = 0;
  {
    const auto& t0 = runs.front().run->result.channels.front().values;
    s_->dt = t0.size() > 1 && t0[1] > t0[0] ? t0[1] - t0[0] : std::max(1e-3, (s_->thi - s_->tlo) / 100);
  }
  if (s_->shownChannels().isEmpty()) {
    // A first look: the lateral acceleration of a vehicle, else the first coordinate.
    QString pick;
    if (s_->index.count("vehicle.ay")) pick = "vehicle.ay";
    for (size_t i = 0; pick.isEmpty() && i < s_->catalog.size(); ++i)
      if (s_->catalog[i].name.startsWith("q.")) pick = s_->catalog[i].name;
    if (pick.isEmpty() && !s_->catalog.empty()) pick = s_->catalog.front().name;
    if (!pick.isEmpty()) s_->wanted = QStringList{pick};
  }
  rebuildTree();
  rebuildChart();
}

void TimeHistoryPanel::clearRuns() {
  s_->runs.clear();
  s_->catalog.clear();
  s_->index.clear();
  rebuildTree();
  rebuildChart();
}

int TimeHistoryPanel::runCount() const { return static_cast<int>(s_->runs.size()); }

QStringList TimeHistoryPanel::runLabels() const {
  QStringList out;
  for (const auto& r : s_->runs) out << r.label;
  return out;
}

void TimeHistoryPanel::setChannels(const QStringList& names) {
  s_->wanted.clear();
  for (const QString& n : names)
    if (!s_->wanted.contains(n)) s_->wanted << n;
  // Unknown names are ignored (kept only while no run has them: a later run may).
  if (!s_->runs.empty()) {
    QStringList known;
    for (const QString& n : s_->wanted)
      if (s_->index.count(n)) known << n;
    s_->wanted = known;
  }
  s_->updatingTree = true;
  for (QTreeWidgetItemIterator it(s_->tree); *it; ++it) {
    const QString n = (*it)->data(0, kNameRole).toString();
    if (!n.isEmpty()) (*it)->setCheckState(0, s_->wanted.contains(n) ? Qt::Checked : Qt::Unchecked);
  }
  s_->updatingTree = false;
  rebuildChart();
}

QStringList TimeHistoryPanel::channels() const { return s_->shownChannels(); }

void TimeHistoryPanel::setFilter(const QString& text) {
  if (s_->filter->text() != text) s_->filter->setText(text);  // textChanged applies it
  else applyFilter();
}

int TimeHistoryPanel::visibleChannelCount() const {
  int n = 0;
  for (QTreeWidgetItemIterator it(s_->tree); *it; ++it)
    if ((*it)->childCount() == 0 && !(*it)->data(0, kNameRole).toString().isEmpty()) {
      bool visible = true;
      for (QTreeWidgetItem* p = *it; p; p = p->parent()) visible = visible && !p->isHidden();
      n += visible;
    }
  return n;
}

void TimeHistoryPanel::setCursorTime(double t) {
  if (!std::isfinite(t)) return;
  s_->cursor = t;
  updateCursor();
}

double TimeHistoryPanel::cursorTime() const { return s_->cursor; }

QChartView* TimeHistoryPanel::chartView() const { return s_->view; }

void TimeHistoryPanel::moveCursorByUser(double t) {
  if (!std::isfinite(t)) return;
  s_->cursor = t;
  updateCursor();
  emit cursorMoved(t);
}

void TimeHistoryPanel::rebuildTree() {
  QTreeWidget* tree = s_->tree;
  // Keep what the user opened.
  std::set<QString> expanded;
  for (QTreeWidgetItemIterator it(tree); *it; ++it)
    if ((*it)->childCount() > 0 && (*it)->isExpanded())
      expanded.insert(((*it)->parent() ? (*it)->parent()->text(0) + "/" : QString()) + (*it)->text(0));
  const bool first = tree->topLevelItemCount() == 0;
  s_->updatingTree = true;
  tree->clear();
  std::vector<const ChannelMeta*> order;
  for (const ChannelMeta& m : s_->catalog) order.push_back(&m);
  std::stable_sort(order.begin(), order.end(),
                   [](const ChannelMeta* a, const ChannelMeta* b) { return groupRank(a->group) < groupRank(b->group); });
  std::map<QString, QTreeWidgetItem*> groups, subs;
  const QStringList shown = s_->shownChannels();
  for (const ChannelMeta* m : order) {
    QTreeWidgetItem*& g = groups[m->group];
    if (!g) {
      g = new QTreeWidgetItem(tree, QStringList{m->group});
      g->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      QFont f = g->font(0);
      f.setBold(true);
      g->setFont(0, f);
    }
    QTreeWidgetItem* parent = g;
    if (!m->sub.isEmpty()) {
      QTreeWidgetItem*& s = subs[m->group + "/" + m->sub];
      if (!s) {
        s = new QTreeWidgetItem(g, QStringList{m->sub});
        s->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      }
      parent = s;
    }
    auto* leaf = new QTreeWidgetItem(parent, QStringList{m->name, m->unit});
    leaf->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable);
    leaf->setData(0, kNameRole, m->name);
    leaf->setCheckState(0, shown.contains(m->name) ? Qt::Checked : Qt::Unchecked);
    const QString tip = m->name + "  [" + m->unit + "]\n" + m->description;
    leaf->setToolTip(0, tip);
    leaf->setToolTip(1, tip);
  }
  for (QTreeWidgetItemIterator it(tree); *it; ++it) {
    QTreeWidgetItem* item = *it;
    if (item->childCount() == 0) continue;
    item->setText(1, QString());
    item->setToolTip(0, tr("%1 channels").arg(item->childCount()));
    const QString key = (item->parent() ? item->parent()->text(0) + "/" : QString()) + item->text(0);
    // First fill: the vehicle group open (the usual start); afterwards as the user left it.
    item->setExpanded(first ? item->text(0) == "Vehicle" : expanded.count(key) > 0);
  }
  // The checked channels' groups open, so that they are seen.
  for (QTreeWidgetItemIterator it(tree, QTreeWidgetItemIterator::Checked); *it; ++it)
    for (QTreeWidgetItem* p = (*it)->parent(); p; p = p->parent()) p->setExpanded(true);
  s_->updatingTree = false;
  applyFilter();
}

void TimeHistoryPanel::applyFilter() {
  const QStringList words = s_->filter->text().simplified().split(QLatin1Char(' '), Qt::SkipEmptyParts);
  // Leaves first (post-order): a group is shown when one of its channels is.
  std::function<bool(QTreeWidgetItem*)> visit = [&](QTreeWidgetItem* item) {
    if (item->childCount() == 0) {
      const QString name = item->data(0, kNameRole).toString();
      const ChannelMeta* m = s_->index.count(name) ? &s_->catalog[s_->index.at(name)] : nullptr;
      bool match = true;
      if (m) {
        const QString hay = m->name + ' ' + m->description + ' ' + m->sub + ' ' + m->unit;
        for (const QString& w : words) match = match && hay.contains(w, Qt::CaseInsensitive);
      }
      item->setHidden(!match);
      return match;
    }
    bool any = false;
    for (int i = 0; i < item->childCount(); ++i) any = visit(item->child(i)) || any;
    item->setHidden(!any);
    if (!words.isEmpty() && any) item->setExpanded(true);
    return any;
  };
  for (int i = 0; i < s_->tree->topLevelItemCount(); ++i) visit(s_->tree->topLevelItem(i));
}

void TimeHistoryPanel::rebuildChart() {
  s_->shown.clear();
  s_->timeAxis = nullptr;
  s_->cursorLine = nullptr;  // children of the old chart, deleted with it
  s_->cursorText = nullptr;
  s_->readout->clear();
  if (s_->runs.empty()) {
    s_->view->showChart(nullptr, tr("No run yet: run a maneuver to see its time histories here."));
    return;
  }
  std::vector<State::Shown> shown = s_->enumerate();
  if (shown.empty()) {
    s_->view->showChart(nullptr, tr("Check channels in the tree on the left to plot them."));
    return;
  }
  // The chart's channels (those some run has), and their units in first-seen order.
  QStringList drawn, units;
  for (const State::Shown& s : shown) {
    if (!drawn.contains(s.meta->name)) drawn << s.meta->name;
    if (!units.contains(s.meta->unit)) units << s.meta->unit;
  }
  const bool oneManeuver = s_->oneManeuver();
  QString title = drawn.size() == 1 ? s_->catalog[s_->index.at(drawn.front())].description + " (" + drawn.front() + ")"
                                    : tr("%1 channels").arg(drawn.size());
  if (oneManeuver && !s_->runs.front().run->maneuver.empty()) title = qstr(s_->runs.front().run->maneuver) + ": " + title;
  if (s_->runs.size() > 1) title += tr(", %1 runs").arg(s_->runs.size());

  auto* chart = new QChart;
  ch::applyStyle(chart, title.toStdString(), Qt::AlignBottom);
  auto* tAxis = ch::valueAxis("t  [s]");
  ch::setNiceRange(tAxis, s_->tlo, s_->thi, 10);
  chart->addAxis(tAxis, Qt::AlignBottom);
  const bool byRun = drawn.size() == 1;  // one channel: a colour per run; several: per channel, a dash per run
  s_->singleChannel = byRun;
  std::vector<QValueAxis*> yAxes;
  for (int u = 0; u < units.size(); ++u) {
    QStringList of;
    for (const QString& n : drawn)
      if (s_->catalog[s_->index.at(n)].unit == units[u]) of << n;
    QString label;
    if (of.size() == 1) label = s_->catalog[s_->index.at(of.front())].description + " (" + of.front() + ")";
    else label = (of.size() > 3 ? QStringList(of.mid(0, 3)).join(", ") + ", …" : of.join(", "));
    auto* axis = ch::valueAxis((label + "  [" + units[u] + "]").toStdString());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const State::Shown& s : shown)
      if (s.meta->unit == units[u])
        for (double v : s.values->values)
          if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
    if (!(lo <= hi)) lo = hi = 0;
    ch::setPaddedRange(axis, lo, hi, 0.05);
    axis->setGridLineVisible(u == 0);  // one grid: the first unit's
    chart->addAxis(axis, u % 2 == 0 ? Qt::AlignLeft : Qt::AlignRight);
    yAxes.push_back(axis);
  }
  for (State::Shown& s : shown) {
    const int ci = static_cast<int>(drawn.indexOf(s.meta->name));
    const QString& label = s_->runs[s.run].label;
    QRgb colour = ch::palette::series(static_cast<size_t>(byRun ? static_cast<int>(s.run) : ci));
    if (byRun && label.startsWith("initial", Qt::CaseInsensitive)) colour = ch::palette::initial;
    const Qt::PenStyle style = byRun ? Qt::SolidLine : kRunStyles[s.run % 6];
    auto* series = ch::lineSeries(s_->displayName(s).toStdString(), colour, byRun && s.run > 0 ? 2.2 : 2.0, style);
    double a = 0, b = 0, c = 0, d = 0;
    series->replace(ch::finitePoints(s.time->values, s.values->values, a, b, c, d));
    ch::addSeries(chart, series, tAxis, yAxes[static_cast<size_t>(units.indexOf(s.meta->unit))]);
    s.series = series;
  }
  // Several value axes: each in the colour of its lines when they share one (a channel per
  // unit), so that a line is read against its axis.
  if (yAxes.size() > 1)
    for (size_t u = 0; u < yAxes.size(); ++u) {
      std::optional<QColor> colour;
      bool one = true;
      for (const State::Shown& s : shown)
        if (s.meta->unit == units[static_cast<qsizetype>(u)]) {
          if (colour && *colour != s.series->color()) one = false;
          colour = s.series->color();
        }
      if (!colour || !one) continue;
      yAxes[u]->setTitleBrush(*colour);
      yAxes[u]->setLabelsColor(*colour);
      yAxes[u]->setLinePenColor(*colour);
    }
  s_->shown = std::move(shown);
  s_->timeAxis = tAxis;
  s_->view->showChart(chart);

  // The time cursor: a line over the plot area with its time, children of the chart so that
  // exports show it too.
  s_->cursorLine = new QGraphicsLineItem(chart);
  s_->cursorLine->setPen(QPen(QColor(0x30, 0x30, 0x30), 1.5, Qt::DashLine));
  s_->cursorLine->setZValue(100);
  s_->cursorText = new QGraphicsSimpleTextItem(chart);
  QFont f;
  f.setPixelSize(13);
  s_->cursorText->setFont(f);
  s_->cursorText->setBrush(QColor(0x30, 0x30, 0x30));
  s_->cursorText->setZValue(100);
  connect(chart, &QChart::plotAreaChanged, this, [this] { updateCursor(); });
  connect(tAxis, &QValueAxis::rangeChanged, this, [this] { updateCursor(); });
  updateCursor();
}

void TimeHistoryPanel::updateCursor() {
  if (!s_->cursorLine || !s_->timeAxis) return;
  QChart* chart = s_->view->chart();
  const QRectF r = chart->plotArea();
  const double lo = s_->timeAxis->min(), hi = s_->timeAxis->max(), t = s_->cursor;
  const bool inside = hi > lo && t >= lo && t <= hi && r.width() > 0;
  s_->cursorLine->setVisible(inside);
  s_->cursorText->setVisible(inside);
  if (inside) {
    const double x = r.left() + (t - lo) / (hi - lo) * r.width();
    s_->cursorLine->setLine(x, r.top(), x, r.bottom());
    s_->cursorText->setText(tr("t = %1 s").arg(num(t, 4)));
    const double w = s_->cursorText->boundingRect().width();
    s_->cursorText->setPos(x + 5 + w > r.right() ? x - 5 - w : x + 5, r.top() + 3);
  }
  // The readout: every shown line at the cursor.
  QStringList parts{tr("<b>t = %1 s</b>").arg(num(t, 5))};
  if (s_->singleChannel && !s_->shown.empty()) parts.front() += " &nbsp; " + s_->shown.front().meta->name.toHtmlEscaped() + ":";
  for (const State::Shown& s : s_->shown) {
    const QColor c = s.series ? s.series->color() : QColor(Qt::black);
    parts << QStringLiteral("<span style=\"color:%1\">■</span> %2 = %3 %4")
                 .arg(c.name(), s_->displayName(s).toHtmlEscaped(),
                      num(interpolate(s.time->values, s.values->values, t), 5), s.meta->unit.toHtmlEscaped());
  }
  s_->readout->setText(s_->shown.empty() ? QString() : parts.join(QStringLiteral(" &nbsp; ")));
}

bool TimeHistoryPanel::exportCsv(const QString& path, QString* error) const {
  const std::vector<State::Shown> shown = s_->enumerate();
  if (shown.empty()) return fail(error, tr("no series shown"));
  QStringList header{QStringLiteral("t [s]")};
  for (const State::Shown& s : shown) header << s_->seriesName(s) + " [" + s.meta->unit + "]";
  QString out = csvLine(header);
  // One row per sample when every line has the same times (the usual overlay of one maneuver);
  // otherwise the union of the times, cells empty where a run has no sample.
  bool same = true;
  for (const State::Shown& s : shown) same = same && s.time->values == shown.front().time->values;
  if (same) {
    const std::vector<double>& t = shown.front().time->values;
    for (size_t i = 0; i < t.size(); ++i) {
      QStringList row{csvNumber(t[i])};
      for (const State::Shown& s : shown) row << csvNumber(s.values->values[i]);
      out += csvLine(row);
    }
  } else {
    std::vector<double> all;
    for (const State::Shown& s : shown) all.insert(all.end(), s.time->values.begin(), s.time->values.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (double t : all) {
      QStringList row{csvNumber(t)};
      for (const State::Shown& s : shown) {
        const auto& tv = s.time->values;
        auto it = std::lower_bound(tv.begin(), tv.end(), t);
        row << (it != tv.end() && *it == t ? csvNumber(s.values->values[static_cast<size_t>(it - tv.begin())]) : QString());
      }
      out += csvLine(row);
    }
  }
  return writeAtomically(path, out.toUtf8(), error);
}

}  // namespace camber::panels
