// Optimization history of a results document (see panels.hpp): the report's designHistoryChart
// and objectiveHistoryChart [Fig. 8] for the chosen optimize study, hover on an iteration for its
// values with units, CSV of the iterations.
#include <cmath>
#include <limits>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSplitter>
#include <QToolTip>
#include <QVBoxLayout>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/panels/chart_view.hpp"
#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

namespace ch = camber::charts;

namespace {

// The iterates as the builders draw them: history entries whose "iteration" exceeds every
// earlier one (history_charts.cpp).
std::vector<const Json*> iterates(const Json& optimize) {
  std::vector<const Json*> out;
  const Json* history = ch::arrayMember(optimize, "history");
  if (!history) return out;
  double last = -std::numeric_limits<double>::infinity();
  for (const Json& h : *history)
    if (auto it = ch::number(h, "iteration"); it && *it > last) {
      out.push_back(&h);
      last = *it;
    }
  return out;
}

}  // namespace

struct HistoryPanel::State {
  Json results;
  std::vector<ch::StudyRef> studies;
  int study = 0;
  std::vector<const Json*> its;  // into results
  QComboBox* studyBox = nullptr;
  QLabel* summary = nullptr;
  ChartView* views[2] = {nullptr, nullptr};

  const Json* studyJson() const {
    return study >= 0 && static_cast<size_t>(study) < studies.size() ? studies[static_cast<size_t>(study)].study : nullptr;
  }
};

HistoryPanel::HistoryPanel(QWidget* parent) : QWidget(parent), s_(std::make_unique<State>()) {
  auto* top = new QHBoxLayout;
  auto* sLabel = new QLabel(tr("&Optimization:"));
  s_->studyBox = new QComboBox;
  s_->studyBox->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  sLabel->setBuddy(s_->studyBox);
  s_->summary = new QLabel;
  s_->summary->setWordWrap(true);
  s_->summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(sLabel);
  top->addWidget(s_->studyBox);
  top->addSpacing(12);
  top->addWidget(s_->summary, 1);
  auto* split = new QSplitter(Qt::Vertical);
  const char* names[2] = {"history-x", "history-f"};
  for (int v = 0; v < 2; ++v) {
    auto* view = new ChartView;
    view->exportName = QString::fromLatin1(names[v]);
    view->setAccessibleName(v == 0 ? tr("Design variables per iteration") : tr("Objectives per iteration"));
    view->csvExporter = [this](const QString& path, QString* error) { return exportCsv(path, error); };
    s_->views[v] = view;
    split->addWidget(view);
    connect(view, &ChartView::hovered, this, [this, v](QPointF p, QPoint vp) {
      ChartView* w = s_->views[v];
      if (s_->its.empty() || !w->chart()->plotArea().contains(p)) {
        QToolTip::hideText();
        return;
      }
      const double it = w->valueAt(p).x();
      const Json* best = nullptr;
      double bestD = 0.5;
      for (const Json* h : s_->its)
        if (auto k = ch::number(*h, "iteration"); k && std::abs(*k - it) <= bestD) {
          bestD = std::abs(*k - it);
          best = h;
        }
      if (!best) {
        QToolTip::hideText();
        return;
      }
      QString title = tr("Iteration %1").arg(num(ch::number(*best, "iteration").value_or(qQNaN())));
      if (auto e = ch::number(*best, "evaluation")) title += tr(" (evaluation %1)").arg(num(*e));
      QString tip = evalTooltip(s_->results, *best, title);
      if (auto g = ch::number(*best, "gradient_norm")) tip += tr("\n|∇| = %1").arg(num(*g));
      QToolTip::showText(w->viewport()->mapToGlobal(vp), tip, w->viewport());
    });
    connect(view, &ChartView::hoverLeft, this, [] { QToolTip::hideText(); });
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(top);
  layout->addWidget(split, 1);
  // Side by side in a wide panel, one above the other in a tall one: the axis titles need height.
  onResize(this, [split](QSize size) {
    const Qt::Orientation o = size.width() > 1.3 * size.height() ? Qt::Horizontal : Qt::Vertical;
    if (split->orientation() != o) split->setOrientation(o);
  });
  connect(s_->studyBox, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (i >= 0) setStudy(i);
  });
  setFocusProxy(s_->studyBox);
  clear();
}

HistoryPanel::~HistoryPanel() = default;

void HistoryPanel::setResults(const nlohmann::json& results) {
  s_->results = results;
  s_->studies = ch::studiesOfKind(s_->results, "optimize");
  {
    const QSignalBlocker block(s_->studyBox);
    s_->studyBox->clear();
    for (const ch::StudyRef& r : s_->studies) s_->studyBox->addItem(qstr(ch::text(*r.study, "name", "optimize")));
  }
  s_->studyBox->setEnabled(s_->studies.size() > 1);
  s_->study = 0;
  rebuild();
}

void HistoryPanel::clear() { setResults(Json::object()); }

int HistoryPanel::studyCount() const { return static_cast<int>(s_->studies.size()); }

void HistoryPanel::setStudy(int index) {
  if (index < 0 || index >= studyCount()) return;
  s_->study = index;
  {
    const QSignalBlocker block(s_->studyBox);
    s_->studyBox->setCurrentIndex(index);
  }
  rebuild();
}

QChartView* HistoryPanel::designView() const { return s_->views[0]; }
QChartView* HistoryPanel::objectiveView() const { return s_->views[1]; }

void HistoryPanel::rebuild() {
  const Json* study = s_->studyJson();
  s_->its = study ? iterates(*study) : std::vector<const Json*>{};
  const QString none = s_->results.empty() ? tr("No results yet: run an optimization to see its history.")
                       : !study            ? tr("No optimize study in these results.")
                                           : tr("The optimization recorded no iteration.");
  s_->views[0]->showChart(study ? ch::designHistoryChart(s_->results, *study) : nullptr, none);
  s_->views[1]->showChart(study ? ch::objectiveHistoryChart(s_->results, *study) : nullptr, none);
  if (!study) {
    s_->summary->clear();
    return;
  }
  QStringList parts;
  QString head = qstr(ch::text(*study, "name", "optimize"));
  QStringList how;
  for (const char* k : {"mode", "algorithm", "gradients"})
    if (const std::string t = ch::text(*study, k); !t.empty()) how << qstr(t) + (std::string(k) == "gradients" ? " gradients" : "");
  if (!how.isEmpty()) head += " (" + how.join(", ") + ")";
  parts << "<b>" + head.toHtmlEscaped() + "</b>";
  QStringList counts;
  for (const char* k : {"iterations", "evaluations", "simulations"})
    if (auto n = ch::number(*study, k)) counts << num(*n) + " " + k;
  if (!counts.isEmpty()) parts << counts.join(", ");
  if (const std::string r = ch::text(*study, "result"); !r.empty()) parts << qstr(r).toHtmlEscaped();
  if (const Json* opt = ch::member(*study, "optimum"); opt && opt->is_object()) {
    QStringList vals;
    const std::vector<double> b = designValues(s_->results, *opt);
    for (size_t j = 0; j < b.size(); ++j)
      vals << qstr(ch::variableName(s_->results, j)) + " = " + num(b[j], 5) + " " + unitText(ch::variableUnit(s_->results, j));
    for (size_t i = 0; i < ch::objectiveCount(s_->results); ++i)
      if (auto f = ch::numberAt(*opt, "f", i)) vals << "f[" + QString::number(i) + "] = " + num(*f);
    parts << tr("optimum: %1 (%2)").arg(vals.join(", ").toHtmlEscaped(), evalState(*opt));
  }
  s_->summary->setText(parts.join(" · "));
}

bool HistoryPanel::exportCsv(const QString& path, QString* error) const {
  if (s_->its.empty()) return fail(error, tr("no iteration shown"));
  QStringList labels;
  for (const Json* h : s_->its) labels << num(ch::number(*h, "iteration").value_or(qQNaN()), 10);
  return writeAtomically(path, evalCsv(s_->results, s_->its, tr("iteration"), labels).toUtf8(), error);
}

}  // namespace camber::panels
