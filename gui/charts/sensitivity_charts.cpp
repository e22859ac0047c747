// Sensitivity study charts: the ranking of the parameters by their largest normalised sensitivity
// (paper Table 2) as horizontal bars, and the normalised sensitivity time histories of the top
// parameters [Figs. 4, 5].
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <QtCharts/QBarCategoryAxis>
#include <QtCharts/QBarSet>
#include <QtCharts/QHorizontalBarSeries>
#include <QtCharts/QLegend>
#include <QtCharts/QLogValueAxis>

#include "gui/charts/charts.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"

namespace camber::charts {

namespace {

const Json* maneuverOf(const Json& sensitivity, size_t m) {
  const Json* ms = arrayMember(sensitivity, "maneuvers");
  return ms && m < ms->size() ? &(*ms)[m] : nullptr;
}

}  // namespace

RankedQuantity rankedQuantity(const Json& ranking) {
  RankedQuantity q;
  std::vector<std::string> units, channels;
  bool coordinates = true;
  for (size_t i = 0; ranking.is_array() && i < ranking.size(); ++i) {
    const Json& e = ranking[i];
    const std::string c = text(e, "coordinate", "");
    const std::string u = text(e, "channel_unit", "m or rad");
    if (!(c.rfind("q.", 0) == 0 || text(e, "channel_unit", "").empty())) coordinates = false;
    if (std::find(units.begin(), units.end(), u) == units.end()) units.push_back(u);
    if (std::find(channels.begin(), channels.end(), c) == channels.end()) channels.push_back(c);
  }
  if (coordinates) return {"q", "", "m or rad"};
  q.symbol.push_back('y');  // not = "y": GCC 12 -Wrestrict false positive
  if (channels.size() == 1) q.channel = channels.front();
  for (const std::string& u : units) {
    if (!q.unit.empty()) q.unit += " or ";
    q.unit += u;
  }
  return q;
}

QChart* sensitivityRankingChart(const Json& sensitivity, size_t m, size_t top) {
  const Json* man = maneuverOf(sensitivity, m);
  const Json* ranking = man ? arrayMember(*man, "ranking") : nullptr;
  if (!ranking || top == 0) return nullptr;
  struct Entry {
    std::string name;
    double value;
  };
  std::vector<Entry> entries;
  for (size_t i = 0; i < ranking->size(); ++i) {
    const Json& e = (*ranking)[i];
    auto v = number(e, "normalised");
    if (!v || !std::isfinite(*v)) continue;
    std::string fallback = "#";
    fallback += std::to_string(i + 1);  // not "#" + ...: GCC 12 -Wrestrict false positive
    entries.push_back({text(e, "name", fallback), std::abs(*v)});
  }
  if (entries.empty()) return nullptr;
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.value > b.value; });
  const size_t shown = std::min(top, entries.size());
  entries.resize(shown);

  const double vmax = entries.front().value;
  double vmin = std::numeric_limits<double>::infinity();
  for (const Entry& e : entries)
    if (e.value > 0) vmin = std::min(vmin, e.value);
  const bool log = vmax > 0 && std::isfinite(vmin) && vmax / vmin > 100;

  auto chart = std::make_unique<QChart>();
  const std::string maneuver = text(*man, "maneuver", "maneuver " + std::to_string(m + 1));
  applyStyle(chart.get(),
             "Sensitivity ranking: " + maneuver + " (top " + std::to_string(shown) + " of " +
                 std::to_string(ranking->size()) + ")");
  chart->legend()->hide();
  const RankedQuantity rq = rankedQuantity(*ranking);
  std::string bar = "max |∂";
  bar += rq.symbol;
  bar += "/∂x|";
  auto* set = new QBarSet(qs(bar));
  set->setColor(QColor::fromRgba(palette::bar));
  set->setBorderColor(QColor::fromRgba(palette::bar));
  QStringList categories;
  double lower = 0;
  // Half a decade at least below the smallest bar, so that it is seen.
  if (log) lower = std::pow(10.0, std::floor(std::log10(vmin / 3)));
  // Largest on top: a horizontal bar axis lists its first category at the bottom.
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    // A zero sensitivity cannot sit on a log axis: its bar starts and ends at the axis minimum.
    *set << (log && it->value <= 0 ? lower : it->value);
    // The value in the label: exact, also for a zero on a log axis.
    categories << qs(it->name + "  " + formatNumber(it->value, 4));
  }
  auto* series = new QHorizontalBarSeries;
  series->append(set);
  series->setBarWidth(0.7);
  chart->addSeries(series);
  auto* cat = new QBarCategoryAxis;
  cat->append(categories);
  styleAxis(cat, "");
  chart->addAxis(cat, Qt::AlignLeft);
  series->attachAxis(cat);
  // Appended piece by piece (GCC 12 reports a false -Wrestrict on "literal" + std::string).
  std::string title = "largest normalised sensitivity max |∂";
  title += rq.symbol;
  title += "/∂x|";
  if (!rq.channel.empty()) {
    title += " of ";
    title += rq.channel;
  }
  title += " over the run  [";
  title += rq.unit;
  title += "]";
  if (log) {
    auto* axis = new QLogValueAxis;
    styleAxis(axis, title + ", log scale");
    axis->setBase(10);
    axis->setLabelFormat("%g");
    // The lower end a hair below the decade, or Qt drops its label.
    axis->setRange(lower * (1 - 1e-6), std::pow(10.0, std::ceil(std::log10(vmax * 1.2))));
    axis->setMinorTickCount(8);
    axis->setMinorGridLineColor(QColor(0xee, 0xee, 0xee));
    chart->addAxis(axis, Qt::AlignBottom);
    series->attachAxis(axis);
  } else {
    auto* axis = valueAxis(title);
    setNiceRange(axis, 0, vmax > 0 ? vmax * 1.2 : 1, 8);
    chart->addAxis(axis, Qt::AlignBottom);
    series->attachAxis(axis);
  }
  return chart.release();
}

QChart* sensitivityHistoryChart(const Json& sensitivity, size_t m, const std::string& channel) {
  const Json* man = maneuverOf(sensitivity, m);
  const Json* histories = man ? arrayMember(*man, "histories") : nullptr;
  if (!histories) return nullptr;
  std::vector<QLineSeries*> lines;
  std::string unit;
  double tlo = std::numeric_limits<double>::infinity(), thi = -tlo, lo = tlo, hi = -tlo;
  for (const Json& h : *histories) {
    if (text(h, "channel") != channel) continue;
    const std::vector<double> t = numbers(h, "t"), v = numbers(h, "values");
    if (t.empty() || t.size() != v.size()) continue;
    auto* s = lineSeries(text(h, "parameter", "parameter " + std::to_string(lines.size() + 1)),
                         palette::series(lines.size()), 2.2);
    s->replace(finitePoints(t, v, tlo, thi, lo, hi));
    if (unit.empty()) unit = text(h, "unit");
    lines.push_back(s);
  }
  if (lines.empty() || tlo > thi) {
    for (QLineSeries* s : lines) delete s;
    return nullptr;
  }
  auto chart = std::make_unique<QChart>();
  applyStyle(chart.get(),
             "Normalised sensitivity of " + channel + ": " + text(*man, "maneuver", "maneuver " + std::to_string(m + 1)),
             Qt::AlignBottom);
  attachTimeAxes(chart.get(), lines, "normalised sensitivity ∂(" + channel + ")/∂x  [" + prettyUnit(unit) + "]", tlo, thi, lo, hi);
  return chart.release();
}

}  // namespace camber::charts
