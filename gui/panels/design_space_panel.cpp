// Design space and objective space of a results document (see panels.hpp): the report's
// designSpaceChart and objectiveSpaceChart in interactive views, with the points they draw
// mapped back to their EVAL objects for hovering (tooltip with units) and clicking (emitted).
#include <cmath>
#include <limits>
#include <optional>

#include <QComboBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QSignalBlocker>
#include <QSplitter>
#include <QToolTip>
#include <QVBoxLayout>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QScatterSeries>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"
#include "gui/panels/chart_view.hpp"
#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

namespace ch = camber::charts;

namespace {

std::optional<QPointF> pairOf(const Json& eval, std::string_view key) {
  const auto a = ch::numberAt(eval, key, 0), b = ch::numberAt(eval, key, 1);
  if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b)) return std::nullopt;
  return QPointF(*a, *b);
}

QString studyLabel(const Json& study, const char* fallback) { return qstr(ch::text(study, "name", fallback)); }

}  // namespace

struct DesignSpacePanel::State {
  // A point drawn in a view: where (axis values), what (the EVAL) and how it is called.
  struct Point {
    QPointF value;
    Json eval;
    QString title;
  };
  Json results;
  std::vector<ch::StudyRef> sweeps;
  int sweep = 0;
  std::vector<Point> points[2];  // 0: design view, 1: objective view
  ChartView* views[2] = {nullptr, nullptr};
  QScatterSeries* ring[2] = {nullptr, nullptr};
  int current[2] = {-1, -1};
  QComboBox* sweepBox = nullptr;
  QLabel* summary = nullptr;

  const Json* sweepJson() const {
    return sweep >= 0 && static_cast<size_t>(sweep) < sweeps.size() ? sweeps[static_cast<size_t>(sweep)].study : nullptr;
  }
  // The point of view v nearest to a chart position, within `radius` pixels; -1 if none.
  int hit(int v, QPointF pos, double radius = 10) const {
    QChart* chart = views[v]->chart();
    if (!views[v]->hasContent() || chart->series().isEmpty()) return -1;
    QAbstractSeries* ref = chart->series().front();
    int best = -1;
    double bestD = radius * radius;
    for (size_t i = 0; i < points[v].size(); ++i) {
      const QPointF p = chart->mapToPosition(points[v][i].value, ref);
      const double d = (p.x() - pos.x()) * (p.x() - pos.x()) + (p.y() - pos.y()) * (p.y() - pos.y());
      if (d <= bestD) {  // ties: the later point, drawn on top
        bestD = d;
        best = static_cast<int>(i);
      }
    }
    return best;
  }
  QString tooltip(int v, int i) const {
    if (i < 0 || static_cast<size_t>(i) >= points[v].size()) return QString();
    const Point& p = points[v][static_cast<size_t>(i)];
    return evalTooltip(results, p.eval, p.title);
  }
};

DesignSpacePanel::DesignSpacePanel(QWidget* parent) : QWidget(parent), s_(std::make_unique<State>()) {
  auto* top = new QHBoxLayout;
  auto* sLabel = new QLabel(tr("&Sweep:"));
  s_->sweepBox = new QComboBox;
  s_->sweepBox->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  sLabel->setBuddy(s_->sweepBox);
  s_->summary = new QLabel;
  s_->summary->setWordWrap(true);
  top->addWidget(sLabel);
  top->addWidget(s_->sweepBox);
  top->addSpacing(12);
  top->addWidget(s_->summary, 1);

  auto* split = new QSplitter(Qt::Horizontal);
  const char* names[2] = {"design-space", "objective-space"};
  for (int v = 0; v < 2; ++v) {
    auto* view = new ChartView;
    view->exportName = QString::fromLatin1(names[v]);
    view->setAccessibleName(v == 0 ? tr("Design space") : tr("Objective space"));
    view->csvExporter = [this](const QString& path, QString* error) { return exportCsv(path, error); };
    s_->views[v] = view;
    split->addWidget(view);
    connect(view, &ChartView::hovered, this, [this, v](QPointF p, QPoint vp) {
      const int i = s_->hit(v, p);
      if (i < 0) {
        QToolTip::hideText();
        return;
      }
      QToolTip::showText(s_->views[v]->viewport()->mapToGlobal(vp), s_->tooltip(v, i) + tr("\n(click: use this design)"),
                         s_->views[v]->viewport());
    });
    connect(view, &ChartView::hoverLeft, this, [] { QToolTip::hideText(); });
    connect(view, &ChartView::clicked, this, [this, v](QPointF p) {
      const int i = s_->hit(v, p);
      if (i < 0) return;
      highlight(v, i);
      emit designPointActivated(s_->points[v][static_cast<size_t>(i)].eval);
    });
    // Keyboard: Page Down / Page Up step through the points, Enter or Space uses the one shown.
    view->keyHook = [this, v](QKeyEvent* e) {
      const int n = static_cast<int>(s_->points[v].size());
      if (n == 0) return false;
      int& cur = s_->current[v];
      if (e->key() == Qt::Key_PageDown || e->key() == Qt::Key_PageUp) {
        cur = cur < 0 ? 0 : (cur + (e->key() == Qt::Key_PageDown ? 1 : n - 1)) % n;
        highlight(v, cur);
        ChartView* w = s_->views[v];
        const QPoint at = w->toViewport(w->chart()->mapToPosition(s_->points[v][static_cast<size_t>(cur)].value,
                                                                  w->chart()->series().front()));
        QToolTip::showText(w->viewport()->mapToGlobal(at), s_->tooltip(v, cur) + tr("\n(Enter: use this design)"),
                           w->viewport());
        return true;
      }
      if ((e->key() == Qt::Key_Return || e->key() == Qt::Key_Enter || e->key() == Qt::Key_Space) && cur >= 0 && cur < n) {
        emit designPointActivated(s_->points[v][static_cast<size_t>(cur)].eval);
        return true;
      }
      return false;
    };
  }
  s_->views[0]->setWhatsThis(s_->views[0]->whatsThis() +
                             tr(" Hover a point for its values; click it (or Page Down / Page Up, then Enter) to use it."));
  s_->views[1]->setWhatsThis(s_->views[0]->whatsThis());
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(top);
  layout->addWidget(split, 1);
  connect(s_->sweepBox, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (i >= 0) setSweep(i);
  });
  setFocusProxy(s_->views[0]);
  clear();
}

DesignSpacePanel::~DesignSpacePanel() = default;

void DesignSpacePanel::setResults(const nlohmann::json& results) {
  s_->results = results;
  s_->sweeps = ch::studiesOfKind(s_->results, "sweep");
  {
    const QSignalBlocker block(s_->sweepBox);
    s_->sweepBox->clear();
    for (const ch::StudyRef& r : s_->sweeps) s_->sweepBox->addItem(studyLabel(*r.study, "sweep"));
  }
  s_->sweepBox->setEnabled(s_->sweeps.size() > 1);
  s_->sweep = 0;
  rebuild();
}

void DesignSpacePanel::clear() { setResults(Json::object()); }

int DesignSpacePanel::sweepCount() const { return static_cast<int>(s_->sweeps.size()); }

void DesignSpacePanel::setSweep(int index) {
  if (index < 0 || index >= sweepCount()) return;
  s_->sweep = index;
  {
    const QSignalBlocker block(s_->sweepBox);
    s_->sweepBox->setCurrentIndex(index);
  }
  rebuild();
}

QChartView* DesignSpacePanel::designView() const { return s_->views[0]; }
QChartView* DesignSpacePanel::objectiveView() const { return s_->views[1]; }

int DesignSpacePanel::pointCount() const { return static_cast<int>(s_->points[0].size()); }

QString DesignSpacePanel::tooltipForPoint(int i) const { return s_->tooltip(0, i); }

nlohmann::json DesignSpacePanel::pointAt(int i) const {
  if (i < 0 || i >= pointCount()) return nullptr;
  return s_->points[0][static_cast<size_t>(i)].eval;
}

void DesignSpacePanel::activatePoint(int i) {
  if (i < 0 || i >= pointCount()) return;
  highlight(0, i);
  emit designPointActivated(s_->points[0][static_cast<size_t>(i)].eval);
}

void DesignSpacePanel::rebuild() {
  const Json& results = s_->results;
  const Json* sweep = s_->sweepJson();
  for (int v = 0; v < 2; ++v) {
    s_->points[v].clear();
    s_->ring[v] = nullptr;
    s_->current[v] = -1;
  }
  // The points as the builders draw them (space_charts.cpp): the sweep's points by their first
  // two x (or f), the optimum of every optimize study, the initial design.
  const QString sweepName = sweep ? studyLabel(*sweep, "sweep") : QString();
  const Json* pts = sweep ? ch::arrayMember(*sweep, "points") : nullptr;
  if (pts)
    for (size_t i = 0; i < pts->size(); ++i) {
      const Json& p = (*pts)[i];
      const QString title = tr("Sweep \"%1\", point %2 of %3").arg(sweepName).arg(i + 1).arg(pts->size());
      if (auto x = pairOf(p, "x")) s_->points[0].push_back({*x, p, title});
      if (!ch::isFailed(p))
        if (auto f = pairOf(p, "f")) s_->points[1].push_back({*f, p, title});
    }
  for (const ch::StudyRef& s : ch::studiesOfKind(results, "pareto"))
    if (const Json* front = ch::arrayMember(*s.study, "points"))
      for (size_t i = 0; i < front->size(); ++i) {
        const Json& p = (*front)[i];
        if (ch::isFailed(p) || ch::text(p, "status") == "dominated") continue;
        if (auto f = pairOf(p, "f")) {
          QString title = tr("Pareto front \"%1\", point %2").arg(studyLabel(*s.study, "pareto")).arg(i + 1);
          if (auto eps = ch::number(p, "epsilon")) title += tr(" (ε = %1)").arg(num(*eps));
          s_->points[1].push_back({*f, p, title});
        }
      }
  std::vector<State::Point> optima[2];
  for (const ch::StudyRef& o : ch::studiesOfKind(results, "optimize")) {
    const Json* opt = ch::member(*o.study, "optimum");
    if (!opt || !opt->is_object()) continue;
    QString title = tr("Optimum of \"%1\"").arg(studyLabel(*o.study, "optimize"));
    const std::string mode = ch::text(*o.study, "mode"), alg = ch::text(*o.study, "algorithm");
    if (!mode.empty() || !alg.empty())
      title += " (" + qstr(mode) + (mode.empty() || alg.empty() ? "" : ", ") + qstr(alg) + ")";
    if (auto x = pairOf(*opt, "x")) optima[0].push_back({*x, *opt, title});
    if (auto f = pairOf(*opt, "f")) optima[1].push_back({*f, *opt, title});
  }
  const Json init = initialEval(results);
  const bool anyDesign = sweep && !s_->points[0].empty();
  if (anyDesign) {
    for (auto& p : optima[0]) s_->points[0].push_back(std::move(p));
    if (auto x0 = ch::initialX(results, 0), x1 = ch::initialX(results, 1); x0 && x1)
      s_->points[0].push_back({QPointF(*x0, *x1), init, tr("Initial design")});
  } else {
    s_->points[0].clear();  // no design figure without a sweep
  }
  for (auto& p : optima[1]) s_->points[1].push_back(std::move(p));
  if (auto f = pairOf(init, "f")) s_->points[1].push_back({*f, init, tr("Initial design")});
  else if (ch::text(results, "normalisation") == "initial" && !init.empty())
    s_->points[1].push_back({QPointF(0, 0), init, tr("Initial design")});

  QChart* design = sweep ? ch::designSpaceChart(results, *sweep) : nullptr;
  QChart* objective = ch::objectiveSpaceChart(results, sweep);
  if (!design) s_->points[0].clear();
  if (!objective) s_->points[1].clear();
  s_->views[0]->showChart(design, !results.is_object() || results.empty()
                                      ? tr("No results yet: run a study (a sweep) to map the design space.")
                                  : !sweep ? tr("No sweep in these results: the design space is mapped by a sweep.")
                                           : tr("The sweep has no point with two design variables to draw."));
  s_->views[1]->showChart(objective, !results.is_object() || results.empty()
                                         ? tr("No results yet: run a sweep or a Pareto study.")
                                         : tr("No point with two objectives to draw (sweep or Pareto front)."));

  QString summary;
  if (sweep) {
    summary = tr("Sweep \"%1\"").arg(sweepName);
    if (const Json* counts = ch::member(*sweep, "counts")) {
      summary += tr(": %1 points, %2 feasible, %3 failed")
                     .arg(num(ch::number(*counts, "total").value_or(pts ? static_cast<double>(pts->size()) : 0)))
                     .arg(num(ch::number(*counts, "feasible").value_or(qQNaN())))
                     .arg(num(ch::number(*counts, "failed").value_or(qQNaN())));
    } else if (pts) {
      summary += tr(": %1 points").arg(pts->size());
    }
    summary += tr(". ");
  }
  if (pointCount() > 0 || !s_->points[1].empty())
    summary += tr("Hover a point for its design and objectives; click it to use its design.");
  s_->summary->setText(summary);
}

void DesignSpacePanel::highlight(int v, int i) {
  ChartView* view = s_->views[v];
  if (!view->hasContent() || i < 0 || static_cast<size_t>(i) >= s_->points[v].size()) return;
  s_->current[v] = i;
  QChart* chart = view->chart();
  if (!s_->ring[v]) {
    auto* ring = ch::ringSeries("selected", ch::palette::initial, 28, 2.0);
    QAbstractSeries* ref = chart->series().front();
    const auto axes = ref->attachedAxes();
    chart->addSeries(ring);
    for (QAbstractAxis* a : axes) ring->attachAxis(a);
    ch::hideFromLegend(chart, ring);
    s_->ring[v] = ring;
  }
  s_->ring[v]->clear();
  s_->ring[v]->append(s_->points[v][static_cast<size_t>(i)].value);
}

bool DesignSpacePanel::exportCsv(const QString& path, QString* error) const {
  if (s_->points[0].empty() && s_->points[1].empty()) return fail(error, tr("no point shown"));
  // The design view's points (or the objective view's when there is no design figure).
  const auto& pts = s_->points[0].empty() ? s_->points[1] : s_->points[0];
  std::vector<const Json*> evals;
  QStringList labels;
  for (const auto& p : pts) {
    evals.push_back(&p.eval);
    labels << p.title;
  }
  return writeAtomically(path, evalCsv(s_->results, evals, tr("point"), labels).toUtf8(), error);
}

}  // namespace camber::panels
