// Line charts against iteration or time: the optimization history [Fig. 8] and the time histories
// of the initial and optimized designs [Figs. 9a, 9b].
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include <QtCharts/QLegend>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"

namespace camber::charts {

namespace {

// One history entry per iteration: those whose "iteration" exceeds every earlier one (the
// optimizer's line-search evaluations repeat the iteration number and are left out).
std::vector<const Json*> iterates(const Json& optimize) {
  std::vector<const Json*> out;
  const Json* history = arrayMember(optimize, "history");
  if (!history) return out;
  double last = -std::numeric_limits<double>::infinity();
  for (const Json& h : *history)
    if (auto it = number(h, "iteration"); it && *it > last) {
      out.push_back(&h);
      last = *it;
    }
  return out;
}

QValueAxis* iterationAxis(const std::vector<const Json*>& its) {
  const double first = number(*its.front(), "iteration").value_or(0), last = number(*its.back(), "iteration").value_or(0);
  auto* axis = valueAxis("iteration  [-]");
  axis->setRange(first - 0.25, last + 0.25);
  axis->setTickType(QValueAxis::TicksDynamic);
  axis->setTickAnchor(0.0);
  axis->setTickInterval(std::max(1.0, std::ceil((last - first) / 12.0)));
  axis->setLabelFormat("%.0f");
  return axis;
}

std::string optimizeTitle(const Json& optimize, const std::string& what) {
  std::string t = "Optimization \"" + text(optimize, "name", "optimize") + "\"";
  const std::string mode = text(optimize, "mode"), alg = text(optimize, "algorithm");
  if (!mode.empty() || !alg.empty()) t += " (" + mode + (mode.empty() || alg.empty() ? "" : ", ") + alg + ")";
  return t + ": " + what;
}

// Readable names of the vehicle channels (README: vehicle.speed|ax|ay|az|roll|...).
std::string channelLabel(const std::string& channel) {
  static const std::map<std::string, std::string> names = {
      {"vehicle.ax", "a_x"},          {"vehicle.ay", "a_y"},        {"vehicle.az", "a_z"},
      {"vehicle.speed", "speed v"},   {"vehicle.roll", "roll φ"},   {"vehicle.pitch", "pitch θ"},
      {"vehicle.yaw", "yaw ψ"},       {"vehicle.yaw_rate", "yaw rate r"}, {"vehicle.sideslip", "sideslip β"}};
  auto it = names.find(channel);
  return it == names.end() ? channel : it->second + " (" + channel + ")";
}

}  // namespace

QChart* designHistoryChart(const Json& results, const Json& optimize) {
  const auto its = iterates(optimize);
  if (its.empty()) return nullptr;
  size_t n = variableCount(results);
  for (const Json* h : its)
    if (const Json* x = arrayMember(*h, "x")) n = std::max(n, x->size());
  if (n == 0) return nullptr;

  auto chart = std::make_unique<QChart>();
  applyStyle(chart.get(), optimizeTitle(optimize, "design variables per iteration"), Qt::AlignRight);
  auto* ax = iterationAxis(its);
  auto* ay = valueAxis("normalised design variable x = (b − lower)/(upper − lower)  [-]");
  // Owned by the chart from here (addAxis keeps them there), so that an early return frees them.
  ax->setParent(chart.get());
  ay->setParent(chart.get());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<QLineSeries*> lines;
  for (size_t j = 0; j < n; ++j) {
    auto* s = lineSeries(variableName(results, j), palette::series(j), 2.5, Qt::SolidLine, true);
    for (const Json* h : its) {
      const auto it = number(*h, "iteration");
      const auto x = numberAt(*h, "x", j);
      if (!x || !std::isfinite(*x)) continue;
      s->append(*it, *x);
      lo = std::min(lo, *x);
      hi = std::max(hi, *x);
    }
    lines.push_back(s);
  }
  if (lo > hi) {
    for (QLineSeries* s : lines) delete s;
    return nullptr;
  }
  // Zoomed on the iterates (a span of 0.1 at least), so that small steps stay visible.
  const double mid = 0.5 * (lo + hi), half = std::max(0.05, 0.5 * (hi - lo));
  setPaddedRange(ay, mid - half, mid + half, 0.06);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (QLineSeries* s : lines) addSeries(chart.get(), s, ax, ay);
  return chart.release();
}

QChart* objectiveHistoryChart(const Json& results, const Json& optimize) {
  const auto its = iterates(optimize);
  if (its.empty()) return nullptr;
  size_t n = objectiveCount(results);
  for (const Json* h : its)
    if (const Json* f = arrayMember(*h, "f")) n = std::max(n, f->size());

  auto chart = std::make_unique<QChart>();
  applyStyle(chart.get(), optimizeTitle(optimize, "objectives per iteration"), Qt::AlignRight);
  auto* ax = iterationAxis(its);
  auto* ay = valueAxis("normalised objective f, γ  [-]");
  ax->setParent(chart.get());  // (as above: freed with the chart on an early return)
  ay->setParent(chart.get());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<QLineSeries*> lines;
  // γ, the minimax bound, equals the largest f at a converged iterate: drawn as a wide light band
  // under the objectives so that the f it coincides with stays visible.
  auto* gamma = lineSeries("γ (bound on every f)", palette::gamma, 10.0, Qt::SolidLine, false);
  for (const Json* h : its)
    if (auto g = number(*h, "gamma"); g && std::isfinite(*g)) {
      gamma->append(*number(*h, "iteration"), *g);
      lo = std::min(lo, *g);
      hi = std::max(hi, *g);
    }
  for (size_t i = 0; i < n; ++i) {
    auto* s = lineSeries("f[" + std::to_string(i) + "] " + objectiveName(results, i), palette::series(i), 2.5,
                         Qt::SolidLine, true);
    for (const Json* h : its)
      if (auto f = numberAt(*h, "f", i); f && std::isfinite(*f)) {
        s->append(*number(*h, "iteration"), *f);
        lo = std::min(lo, *f);
        hi = std::max(hi, *f);
      }
    if (s->count() > 0) lines.push_back(s);
    else delete s;
  }
  if (gamma->count() > 0) lines.insert(lines.begin(), gamma);
  else delete gamma;
  if (lines.empty()) return nullptr;
  setPaddedRange(ay, lo, hi, 0.06);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (QLineSeries* s : lines) addSeries(chart.get(), s, ax, ay);
  return chart.release();
}

QChart* timeHistoryChart(const Json& results, const std::string& maneuver, const std::string& channel) {
  const Json* runs = arrayMember(results, "runs");
  if (!runs) return nullptr;
  std::vector<QLineSeries*> lines;
  std::vector<std::string> optimumStudies;
  bool haveInitial = false;
  std::string unit, objective;
  double tlo = std::numeric_limits<double>::infinity(), thi = -tlo, lo = tlo, hi = -tlo;
  for (const Json& r : *runs) {
    if (text(r, "maneuver") != maneuver || text(r, "channel") != channel) continue;
    const std::vector<double> t = numbers(r, "t"), v = numbers(r, "values");
    if (t.empty() || t.size() != v.size()) continue;
    const std::string design = text(r, "design"), study = text(r, "study");
    QLineSeries* s = nullptr;
    if (design == "initial") {
      if (haveInitial) continue;  // the same initial run listed for several studies
      haveInitial = true;
      s = lineSeries("initial design", palette::initial, 1.8);
    } else if (design == "optimum") {
      s = lineSeries("optimum" + (study.empty() ? std::string() : " (" + study + ")"),
                     palette::optimum(optimumStudies.size()), 2.4);
      optimumStudies.push_back(study);
    } else {
      s = lineSeries(design.empty() ? "run" : design, palette::series(lines.size()), 2.0, Qt::DashLine);
    }
    s->replace(finitePoints(t, v, tlo, thi, lo, hi));
    if (unit.empty()) unit = text(r, "unit");
    if (objective.empty()) objective = text(r, "objective");
    lines.push_back(s);
  }
  if (lines.empty() || tlo > thi) {
    for (QLineSeries* s : lines) delete s;
    return nullptr;
  }
  // The initial design first in the legend, drawn under the optima.
  std::stable_sort(lines.begin(), lines.end(), [](QLineSeries* a, QLineSeries* b) {
    return a->name() == "initial design" && b->name() != "initial design";
  });
  auto chart = std::make_unique<QChart>();
  applyStyle(chart.get(),
             maneuver + ": " + channelLabel(channel) + (objective.empty() ? "" : " (" + objective + ")") +
                 ", initial vs optimized",
             Qt::AlignBottom);
  attachTimeAxes(chart.get(), lines, channelLabel(channel) + "  [" + prettyUnit(unit) + "]", tlo, thi, lo, hi);
  return chart.release();
}

}  // namespace camber::charts
