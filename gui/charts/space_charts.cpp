// Scatter charts in design space and objective space: the sweep [Fig. 7a, 7b], the Pareto fronts,
// the optima, and the multistart runs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <QtCharts/QLegend>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"

namespace camber::charts {

namespace {

using Shape = QScatterSeries::MarkerShape;

// Running bounds of the plotted values, for the axis ranges.
struct Bounds {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

std::optional<QPointF> pointOf(const Json& eval, std::string_view key, size_t i, size_t j) {
  const auto a = numberAt(eval, key, i), b = numberAt(eval, key, j);
  if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b)) return std::nullopt;
  return QPointF(*a, *b);
}

std::string withCount(const std::string& name, qsizetype n) { return name + " (" + std::to_string(n) + ")"; }

// Adds the series that have points (an empty series would still take a legend entry).
void addNonEmpty(QChart* chart, std::initializer_list<QXYSeries*> series, QAbstractAxis* x, QAbstractAxis* y) {
  for (QXYSeries* s : series) {
    if (s->count() > 0) addSeries(chart, s, x, y);
    else delete s;
  }
}

void deleteAll(std::initializer_list<QXYSeries*> series) {
  for (QXYSeries* s : series) delete s;
}

// The design-variable span of variable j, "b in [lower, upper] unit", for the axis titles.
std::string boundsText(const Json& results, size_t j) {
  const Json* vars = arrayMember(results, "design_variables");
  if (!vars || j >= vars->size()) return "";
  const auto lo = number((*vars)[j], "lower"), hi = number((*vars)[j], "upper");
  if (!lo || !hi) return "";
  return ", b in [" + formatNumber(*lo) + ", " + formatNumber(*hi) + "] " + prettyUnit(variableUnit(results, j));
}

// Axes of x-space (first two design variables), [0, 1] or wider when points lie outside.
std::pair<QValueAxis*, QValueAxis*> designAxes(QChart* chart, const Json& results, Bounds bx, Bounds by) {
  auto* ax = valueAxis("normalised " + variableName(results, 0) + ": x = (b − lower)/(upper − lower)" +
                       boundsText(results, 0) + "  [-]");
  auto* ay = valueAxis("normalised " + variableName(results, 1) + boundsText(results, 1) + "  [-]");
  for (auto [axis, b] : {std::pair{ax, bx}, std::pair{ay, by}}) {
    const double lo = std::min(0.0, b.empty() ? 0.0 : b.lo), hi = std::max(1.0, b.empty() ? 1.0 : b.hi);
    axis->setRange(lo - 0.03 * (hi - lo), hi + 0.03 * (hi - lo));
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
    axis->setTickInterval(hi - lo > 2 ? 0.5 : 0.1);
    axis->setLabelFormat("%.1f");
  }
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  return {ax, ay};
}

size_t designDimension(const Json& results, const Json* points) {
  size_t n = variableCount(results);
  if (points)
    for (const Json& p : *points)
      if (const Json* x = arrayMember(p, "x")) n = std::max(n, x->size());
  return n;
}

// The initial design's f: from the first optimize study's "initial" evaluation, else 0 when the
// normalisation is "initial" (f = (psi - psi(b0)) / |psi(b0)| vanishes there by definition).
std::optional<QPointF> initialF(const Json& results) {
  for (const StudyRef& o : studiesOfKind(results, "optimize"))
    if (const Json* init = member(*o.study, "initial"))
      if (auto p = pointOf(*init, "f", 0, 1)) return p;
  if (text(results, "normalisation") == "initial") return QPointF(0, 0);
  return std::nullopt;
}

}  // namespace

QChart* designSpaceChart(const Json& results, const Json& sweep) {
  const Json* points = arrayMember(sweep, "points");
  if (!points || points->empty() || designDimension(results, points) < 2) return nullptr;

  auto chart = std::make_unique<QChart>();
  auto* feas = scatterSeries("feasible", palette::feasible, Shape::MarkerShapeCircle, 10);
  auto* infeas = scatterSeries("infeasible", palette::infeasible, Shape::MarkerShapeCircle, 10);
  auto* fail = crossSeries("failed", palette::failed, 12);
  auto* nondom = ringSeries("non-dominated", palette::nondominated, 19);
  Bounds bx, by;
  std::vector<std::optional<QPointF>> xy(points->size());
  for (size_t i = 0; i < points->size(); ++i) {
    const Json& p = (*points)[i];
    xy[i] = pointOf(p, "x", 0, 1);
    if (!xy[i]) continue;
    bx.add(xy[i]->x());
    by.add(xy[i]->y());
    (isFailed(p) ? fail : isFeasible(p) ? feas : infeas)->append(*xy[i]);
  }
  if (const Json* nd = arrayMember(sweep, "nondominated"))
    for (const Json& k : *nd)
      if (k.is_number_unsigned() && k.get<size_t>() < xy.size() && xy[k.get<size_t>()])
        nondom->append(*xy[k.get<size_t>()]);
  if (feas->count() + infeas->count() + fail->count() == 0) {
    deleteAll({feas, infeas, fail, nondom});
    return nullptr;
  }
  feas->setName(qs(withCount("feasible", feas->count())));
  infeas->setName(qs(withCount("infeasible", infeas->count())));
  fail->setName(qs(withCount("failed", fail->count())));
  nondom->setName(qs(withCount("non-dominated", nondom->count())));

  auto* init = scatterSeries("initial design", palette::initial, Shape::MarkerShapeStar, 22);
  if (auto x0 = initialX(results, 0), x1 = initialX(results, 1); x0 && x1) init->append(*x0, *x1);
  std::vector<QXYSeries*> optima;
  for (const StudyRef& o : studiesOfKind(results, "optimize")) {
    const Json* opt = member(*o.study, "optimum");
    auto p = opt ? pointOf(*opt, "x", 0, 1) : std::nullopt;
    if (!p) continue;
    auto* s = scatterSeries("optimum (" + text(*o.study, "name", "optimize") + ")", palette::optimum(optima.size()),
                            Shape::MarkerShapeRotatedRectangle, 20, palette::outline);
    s->append(*p);
    bx.add(p->x());
    by.add(p->y());
    optima.push_back(s);
  }

  std::string title = "Design space: sweep \"" + text(sweep, "name", "sweep") + "\"";
  const std::string sample = text(sweep, "sample");
  title += " (" + (sample.empty() ? std::string() : sample + ", ") + std::to_string(points->size()) + " points";
  const size_t dim = designDimension(results, points);
  title += dim > 2 ? ", first 2 of " + std::to_string(dim) + " variables)" : ")";
  applyStyle(chart.get(), title, Qt::AlignRight);
  auto [ax, ay] = designAxes(chart.get(), results, bx, by);
  addNonEmpty(chart.get(), {feas, infeas, fail, nondom, init}, ax, ay);
  for (QXYSeries* s : optima) addSeries(chart.get(), s, ax, ay);
  return chart.release();
}

QChart* objectiveSpaceChart(const Json& results, const Json* sweep) {
  const auto fronts = studiesOfKind(results, "pareto");
  const Json* points = sweep ? arrayMember(*sweep, "points") : nullptr;
  if (!points && fronts.empty()) return nullptr;
  // Two objectives at least: named in the file, or present in the points.
  size_t nobj = objectiveCount(results);
  auto widen = [&](const Json* pts) {
    if (pts)
      for (const Json& p : *pts)
        if (const Json* f = arrayMember(p, "f")) nobj = std::max(nobj, f->size());
  };
  widen(points);
  for (const StudyRef& s : fronts) widen(arrayMember(*s.study, "points"));
  if (nobj < 2) return nullptr;

  auto chart = std::make_unique<QChart>();
  Bounds bx, by;
  auto track = [&](const QPointF& p) {
    bx.add(p.x());
    by.add(p.y());
  };
  auto* feas = scatterSeries("feasible", palette::feasible, Shape::MarkerShapeCircle, 10);
  auto* infeas = scatterSeries("infeasible", palette::infeasible, Shape::MarkerShapeCircle, 10);
  auto* nondom = ringSeries("non-dominated", palette::nondominated, 19);
  qsizetype failed = 0;
  if (points) {
    std::vector<std::optional<QPointF>> ff(points->size());
    for (size_t i = 0; i < points->size(); ++i) {
      const Json& p = (*points)[i];
      ff[i] = isFailed(p) ? std::nullopt : pointOf(p, "f", 0, 1);
      if (!ff[i]) {
        ++failed;
        continue;
      }
      // Infeasible points can lie far out (designs near the suspension's collapse): they widen
      // the view only near the rest (below), so the feasible cloud stays readable.
      if (isFeasible(p)) track(*ff[i]);
      (isFeasible(p) ? feas : infeas)->append(*ff[i]);
    }
    if (const Json* nd = arrayMember(*sweep, "nondominated"))
      for (const Json& k : *nd)
        if (k.is_number_unsigned() && k.get<size_t>() < ff.size() && ff[k.get<size_t>()])
          nondom->append(*ff[k.get<size_t>()]);
  }
  feas->setName(qs(withCount("feasible", feas->count())));
  infeas->setName(qs(withCount("infeasible", infeas->count())));
  nondom->setName(qs(withCount("non-dominated", nondom->count())));
  // Failed points have no objective values: listed in the legend with their count, not drawn.
  QXYSeries* fail = failed ? crossSeries("failed: " + std::to_string(failed) + ", no f", palette::failed, 12) : nullptr;

  std::vector<QXYSeries*> lines;
  for (const StudyRef& s : fronts) {
    const Json* pts = arrayMember(*s.study, "points");
    if (!pts) continue;
    auto* line = lineSeries("", lines.empty() ? palette::pareto : palette::series(4 + lines.size()), 2.5,
                            Qt::SolidLine, true);
    for (const Json& p : *pts)
      if (auto q = isFailed(p) || text(p, "status") == "dominated" ? std::nullopt : pointOf(p, "f", 0, 1)) {
        line->append(*q);
        track(*q);
      }
    line->setName(qs("Pareto front \"" + text(*s.study, "name", "pareto") + "\" (" + std::to_string(line->count()) +
                     " points)"));
    if (line->count() == 0) {
      delete line;
      continue;
    }
    lines.push_back(line);
  }

  auto* init = scatterSeries("initial design", palette::initial, Shape::MarkerShapeStar, 22);
  if (auto p = initialF(results)) {  // context only: alone it does not make a figure
    init->append(*p);
    track(*p);
  }
  std::vector<QXYSeries*> optima;
  for (const StudyRef& o : studiesOfKind(results, "optimize")) {
    const Json* opt = member(*o.study, "optimum");
    auto p = opt ? pointOf(*opt, "f", 0, 1) : std::nullopt;
    if (!p) continue;
    auto* s = scatterSeries("optimum (" + text(*o.study, "name", "optimize") + ")", palette::optimum(optima.size()),
                            Shape::MarkerShapeRotatedRectangle, 20, palette::outline);
    s->append(*p);
    track(*p);
    optima.push_back(s);
  }
  if (feas->count() + infeas->count() == 0 && lines.empty()) {
    deleteAll({feas, infeas, nondom, init, fail});
    for (QXYSeries* s : optima) delete s;
    for (QXYSeries* s : lines) delete s;
    return nullptr;  // no sweep or front point with objectives
  }

  // Infeasible points within one span of the rest widen the view; those farther out are counted.
  qsizetype outside = 0;
  {
    const Bounds core_x = bx, core_y = by;
    const double sx = std::max(core_x.hi - core_x.lo, 1e-9), sy = std::max(core_y.hi - core_y.lo, 1e-9);
    for (const QPointF& q : infeas->points()) {
      const bool near = !(core_x.lo <= core_x.hi) ||
                        (q.x() >= core_x.lo - sx && q.x() <= core_x.hi + sx && q.y() >= core_y.lo - sy && q.y() <= core_y.hi + sy);
      if (near) track(q);
      else ++outside;
    }
  }
  if (outside) infeas->setName(qs(withCount("infeasible", infeas->count()) + ", " + std::to_string(outside) + " outside the view"));

  std::string title = nobj > 2 ? "Objective space (f[0], f[1] of " + std::to_string(nobj) + ")" : "Objective space";
  const std::string norm = text(results, "normalisation");
  if (norm == "initial") title += ": f = (ψ − ψ(b0)) / |ψ(b0)|";
  else if (!norm.empty()) title += " (normalisation \"" + norm + "\")";
  applyStyle(chart.get(), title, Qt::AlignRight);
  auto* ax = valueAxis("f[0]: " + objectiveName(results, 0) + " ψ normalised  [-]");
  auto* ay = valueAxis("f[1]: " + objectiveName(results, 1) + " ψ normalised  [-]");
  setPaddedRange(ax, bx.lo, bx.hi, 0.06);
  setPaddedRange(ay, by.lo, by.hi, 0.06);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  addNonEmpty(chart.get(), {feas, infeas, nondom}, ax, ay);
  if (fail) addSeries(chart.get(), fail, ax, ay);
  for (QXYSeries* s : lines) addSeries(chart.get(), s, ax, ay);
  addNonEmpty(chart.get(), {init}, ax, ay);
  for (QXYSeries* s : optima) addSeries(chart.get(), s, ax, ay);
  return chart.release();
}

QChart* multistartChart(const Json& results, const Json& multistart) {
  const Json* runs = arrayMember(multistart, "runs");
  if (!runs || runs->empty()) return nullptr;
  size_t dim = variableCount(results);
  for (const Json& r : *runs)
    if (const Json* s = member(r, "start"))
      if (const Json* x = arrayMember(*s, "x")) dim = std::max(dim, x->size());
  if (dim < 2) return nullptr;

  auto chart = std::make_unique<QChart>();
  Bounds bx, by;
  auto track = [&](const QPointF& p) {
    bx.add(p.x());
    by.add(p.y());
  };
  auto* starts = ringSeries("start", palette::start, 13, 2.0);
  auto* failedEnds = crossSeries("failed end", palette::failed, 12);
  std::vector<QXYSeries*> joins, clusters;  // clusters[c]: the ends of cluster c
  std::vector<size_t> clusterRuns;
  auto* best = ringSeries("best run", palette::outline, 24, 2.0);
  const auto bestIndex = number(multistart, "best");
  for (size_t i = 0; i < runs->size(); ++i) {
    const Json& r = (*runs)[i];
    const Json* s = member(r, "start");
    const Json* e = member(r, "end");
    auto ps = s ? pointOf(*s, "x", 0, 1) : std::nullopt;
    auto pe = e ? pointOf(*e, "x", 0, 1) : std::nullopt;
    if (ps) {
      starts->append(*ps);
      track(*ps);
    }
    if (!pe) continue;
    track(*pe);
    if (ps) {
      auto* join = lineSeries(joins.empty() ? "start → end" : "", palette::start, 1.4, Qt::DashLine);
      join->append(*ps);
      join->append(*pe);
      joins.push_back(join);
    }
    if (isFailed(*e)) {
      failedEnds->append(*pe);
      continue;
    }
    const auto c = number(r, "cluster");
    const size_t k = c && *c >= 0 && *c < 1000 ? static_cast<size_t>(*c) : 0;
    while (clusters.size() <= k) {
      clusters.push_back(scatterSeries("", palette::optimum(clusters.size()), Shape::MarkerShapeCircle, 13, palette::outline));
      clusterRuns.push_back(0);
    }
    clusters[k]->append(*pe);
    ++clusterRuns[k];
    if (bestIndex && *bestIndex == static_cast<double>(i)) best->append(*pe);
  }
  if (bx.empty()) {
    deleteAll({starts, failedEnds, best});
    for (QXYSeries* s : joins) delete s;
    for (QXYSeries* s : clusters) delete s;
    return nullptr;
  }
  for (size_t k = 0; k < clusters.size(); ++k)
    clusters[k]->setName(qs("end, cluster " + std::to_string(k + 1) + " (" + std::to_string(clusterRuns[k]) +
                            (clusterRuns[k] == 1 ? " run)" : " runs)")));
  starts->setName(qs(withCount("start", starts->count())));
  failedEnds->setName(qs(withCount("failed end", failedEnds->count())));
  auto* init = scatterSeries("initial design", palette::initial, Shape::MarkerShapeStar, 22);
  if (auto x0 = initialX(results, 0), x1 = initialX(results, 1); x0 && x1) init->append(*x0, *x1);

  applyStyle(chart.get(),
             "Multistart \"" + text(multistart, "name", "multistart") + "\": " + std::to_string(runs->size()) +
                 " runs, start → end in design space",
             Qt::AlignRight);
  auto [ax, ay] = designAxes(chart.get(), results, bx, by);
  for (size_t i = 0; i < joins.size(); ++i) {
    addSeries(chart.get(), joins[i], ax, ay);
    if (i > 0) hideFromLegend(chart.get(), joins[i]);
  }
  addNonEmpty(chart.get(), {starts, init}, ax, ay);
  for (QXYSeries* s : clusters) addNonEmpty(chart.get(), {s}, ax, ay);
  addNonEmpty(chart.get(), {failedEnds, best}, ax, ay);
  return chart.release();
}

}  // namespace camber::charts
