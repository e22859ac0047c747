// Helpers shared by the panels (see panel_support.hpp).
#include "gui/panels/panel_support.hpp"

#include <cctype>
#include <cmath>
#include <limits>

#include <QEvent>
#include <QFont>
#include <QResizeEvent>
#include <QSaveFile>
#include <QWidget>
#include <QtCharts/QLegend>

#include "gui/charts/json_access.hpp"
#include "gui/charts/style.hpp"

namespace camber::panels {

namespace ch = camber::charts;

namespace {
class ResizeWatcher : public QObject {
 public:
  ResizeWatcher(QWidget* w, std::function<void(QSize)> f) : QObject(w), f_(std::move(f)) { w->installEventFilter(this); }
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::Resize) f_(static_cast<QResizeEvent*>(event)->size());
    return QObject::eventFilter(watched, event);
  }

 private:
  std::function<void(QSize)> f_;
};
}  // namespace

void onResize(QWidget* w, std::function<void(QSize)> f) { new ResizeWatcher(w, std::move(f)); }

QChart* placeholderChart(const QString& text) {
  auto* chart = new QChart;
  ch::applyStyle(chart, "");
  QFont f;
  f.setPixelSize(15);
  chart->setTitleFont(f);
  chart->setTitleBrush(QColor(0x70, 0x70, 0x70));
  chart->setTitle(text.isEmpty() ? QObject::tr("Nothing to show") : text);
  chart->legend()->hide();
  chart->setProperty("camberPlaceholder", true);
  return chart;
}

bool isPlaceholder(const QChart* chart) { return !chart || chart->property("camberPlaceholder").toBool(); }

bool writeAtomically(const QString& path, const QByteArray& bytes, QString* error) {
  if (path.isEmpty()) return fail(error, QObject::tr("no file name"));
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return fail(error, file.errorString());
  if (file.write(bytes) != bytes.size()) {
    const QString why = file.errorString();
    file.cancelWriting();
    return fail(error, why);
  }
  if (!file.commit()) return fail(error, file.errorString());
  return true;
}

QString csvField(const QString& s) {
  if (!s.contains(QLatin1Char(',')) && !s.contains(QLatin1Char('"')) && !s.contains(QLatin1Char('\n')) &&
      !s.contains(QLatin1Char('\r')))
    return s;
  QString q = s;
  q.replace(QLatin1String("\""), QLatin1String("\"\""));
  return QLatin1Char('"') + q + QLatin1Char('"');
}

QString csvLine(const QStringList& fields) {
  QStringList out;
  out.reserve(fields.size());
  for (const QString& f : fields) out << csvField(f);
  return out.join(QLatin1Char(',')) + QLatin1Char('\n');
}

QString csvNumber(double v) { return std::isfinite(v) ? QString::number(v, 'g', 10) : QString(); }

QString qstr(const std::string& s) { return QString::fromStdString(s); }
QString unitText(const std::string& unit) {
  // charts::prettyUnit turns "m/s^1.5" into "m/s¹.5": a fractional power stays as written.
  for (size_t i = 0; i + 2 < unit.size(); ++i)
    if (unit[i] == '^' && std::isdigit(static_cast<unsigned char>(unit[i + 1])) && unit[i + 2] == '.') return qstr(unit);
  return qstr(ch::prettyUnit(unit));
}
QString num(double v, int digits) { return qstr(ch::formatNumber(v, digits)); }

namespace {

const Json* entry(const Json& results, std::string_view list, size_t i) {
  const Json* a = ch::arrayMember(results, list);
  return a && i < a->size() && (*a)[i].is_object() ? &(*a)[i] : nullptr;
}

double at(const Json& eval, std::string_view key, size_t i) {
  auto v = ch::numberAt(eval, key, i);
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}

size_t arraySize(const Json& eval, std::string_view key) {
  const Json* a = ch::arrayMember(eval, key);
  return a ? a->size() : 0;
}

// Breaks a long message into lines of at most `width` characters at spaces.
QString wrap(const QString& s, int width = 90) {
  QStringList lines;
  QString line;
  for (const QString& word : s.split(QLatin1Char(' '), Qt::SkipEmptyParts)) {
    if (!line.isEmpty() && line.size() + 1 + word.size() > width) {
      lines << line;
      line.clear();
    }
    line += (line.isEmpty() ? QString() : QStringLiteral(" ")) + word;
  }
  if (!line.isEmpty()) lines << line;
  return lines.join(QStringLiteral("\n    "));
}

QString constraintName(const Json& results, size_t k) {
  const Json* c = entry(results, "constraints", k);
  const std::string n = c ? ch::text(*c, "name") : "";
  const std::string m = c ? ch::text(*c, "maneuver") : "";
  QString s = n.empty() ? QStringLiteral("g[%1]").arg(k) : qstr(n);
  if (!m.empty()) s += QStringLiteral(" (") + qstr(m) + QLatin1Char(')');
  return s;
}

QString objectiveUnit(const Json& results, size_t i) {
  const Json* o = entry(results, "objectives", i);
  return unitText(o ? ch::text(*o, "unit") : "");
}

}  // namespace

std::vector<double> designValues(const Json& results, const Json& eval) {
  const size_t n = std::max({ch::variableCount(results), arraySize(eval, "x"), arraySize(eval, "b")});
  std::vector<double> b(n, std::numeric_limits<double>::quiet_NaN());
  for (size_t j = 0; j < n; ++j) {
    b[j] = at(eval, "b", j);
    if (std::isfinite(b[j])) continue;
    const Json* v = entry(results, "design_variables", j);
    const double x = at(eval, "x", j);
    if (!v || !std::isfinite(x)) continue;
    const auto lo = ch::number(*v, "lower"), hi = ch::number(*v, "upper");
    if (lo && hi) b[j] = *lo + x * (*hi - *lo);
  }
  return b;
}

Json initialEval(const Json& results) {
  for (const ch::StudyRef& o : ch::studiesOfKind(results, "optimize"))
    if (const Json* init = ch::member(*o.study, "initial"); init && init->is_object()) return *init;
  const size_t n = ch::variableCount(results);
  if (n == 0) return Json::object();
  Json e = Json::object();
  e["x"] = Json::array();
  e["b"] = Json::array();
  for (size_t j = 0; j < n; ++j) {
    const Json* v = entry(results, "design_variables", j);
    const auto x = ch::initialX(results, j);
    const auto b = v ? ch::number(*v, "initial") : std::nullopt;
    if (!x) return Json::object();
    e["x"].push_back(*x);
    if (b) e["b"].push_back(*b);
    else e["b"].push_back(nullptr);
  }
  if (ch::text(results, "normalisation") == "initial" && ch::objectiveCount(results) > 0) {
    e["f"] = Json::array();
    for (size_t i = 0; i < ch::objectiveCount(results); ++i) e["f"].push_back(0.0);
  }
  return e;
}

QString evalState(const Json& eval) {
  if (ch::isFailed(eval)) return QStringLiteral("failed");
  return ch::isFeasible(eval) ? QStringLiteral("feasible") : QStringLiteral("infeasible");
}

QString evalTooltip(const Json& results, const Json& eval, const QString& title) {
  QStringList lines;
  const bool failed = ch::isFailed(eval);
  lines << title + QStringLiteral(": ") + evalState(eval);
  const std::vector<double> b = designValues(results, eval);
  for (size_t j = 0; j < b.size(); ++j) {
    QString l = qstr(ch::variableName(results, j)) + QStringLiteral(" = ") + num(b[j], 5) + QLatin1Char(' ') +
                unitText(ch::variableUnit(results, j));
    const double x = at(eval, "x", j);
    if (std::isfinite(x)) l += QStringLiteral("   (x = ") + num(x, 4) + QLatin1Char(')');
    lines << l;
  }
  const size_t nobj = std::max({ch::objectiveCount(results), arraySize(eval, "f"), arraySize(eval, "psi")});
  for (size_t i = 0; i < nobj; ++i) {
    const double psi = at(eval, "psi", i), f = at(eval, "f", i);
    if (!std::isfinite(psi) && !std::isfinite(f)) {
      if (!failed) lines << qstr(ch::objectiveName(results, i)) + QStringLiteral(": —");
      continue;
    }
    QString l = qstr(ch::objectiveName(results, i)) + QStringLiteral(" ψ = ");
    l += std::isfinite(psi) ? num(psi, 5) + QLatin1Char(' ') + objectiveUnit(results, i) : QStringLiteral("—");
    if (std::isfinite(f)) l += QStringLiteral("   (f = ") + num(f, 4) + QLatin1Char(')');
    lines << l;
  }
  if (auto g = ch::number(eval, "gamma"); g && std::isfinite(*g)) lines << QStringLiteral("γ = ") + num(*g, 4);
  const size_t ng = arraySize(eval, "g");
  if (ng > 0) {
    lines << QStringLiteral("constraints g (feasible ≤ 0):");
    for (size_t k = 0; k < ng; ++k) lines << QStringLiteral("  ") + constraintName(results, k) + QStringLiteral(" = ") +
                                               num(at(eval, "g", k), 4);
  }
  if (failed) {
    const std::string cause = ch::text(eval, "cause");
    if (!cause.empty()) lines << QStringLiteral("cause: ") + wrap(qstr(cause));
  }
  return lines.join(QLatin1Char('\n'));
}

QString evalCsv(const Json& results, const std::vector<const Json*>& evals, const QString& labelHeader,
                const QStringList& labels) {
  size_t nv = ch::variableCount(results), no = ch::objectiveCount(results), ng = 0;
  for (const Json* e : evals) {
    nv = std::max({nv, arraySize(*e, "x"), arraySize(*e, "b")});
    no = std::max({no, arraySize(*e, "f"), arraySize(*e, "psi")});
    ng = std::max(ng, arraySize(*e, "g"));
  }
  QStringList header{labelHeader, QStringLiteral("status"), QStringLiteral("feasible")};
  for (size_t j = 0; j < nv; ++j) header << QStringLiteral("x.") + qstr(ch::variableName(results, j)) + QStringLiteral(" [-]");
  for (size_t j = 0; j < nv; ++j)
    header << qstr(ch::variableName(results, j)) + QStringLiteral(" [") + unitText(ch::variableUnit(results, j)) +
                  QLatin1Char(']');
  for (size_t i = 0; i < no; ++i)
    header << QStringLiteral("psi.") + qstr(ch::objectiveName(results, i)) + QStringLiteral(" [") +
                  objectiveUnit(results, i) + QLatin1Char(']');
  for (size_t i = 0; i < no; ++i) header << QStringLiteral("f.") + qstr(ch::objectiveName(results, i)) + QStringLiteral(" [-]");
  for (size_t k = 0; k < ng; ++k) header << QStringLiteral("g.") + constraintName(results, k) + QStringLiteral(" [-]");
  bool gamma = false;
  for (const Json* e : evals) gamma = gamma || ch::number(*e, "gamma").has_value();
  if (gamma) header << QStringLiteral("gamma [-]");
  QString out = csvLine(header);
  for (size_t r = 0; r < evals.size(); ++r) {
    const Json& e = *evals[r];
    QStringList row{r < static_cast<size_t>(labels.size()) ? labels[static_cast<qsizetype>(r)] : QString::number(r),
                    evalState(e), ch::isFeasible(e) ? QStringLiteral("true") : QStringLiteral("false")};
    for (size_t j = 0; j < nv; ++j) row << csvNumber(at(e, "x", j));
    const std::vector<double> b = designValues(results, e);
    for (size_t j = 0; j < nv; ++j) row << csvNumber(j < b.size() ? b[j] : std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < no; ++i) row << csvNumber(at(e, "psi", i));
    for (size_t i = 0; i < no; ++i) row << csvNumber(at(e, "f", i));
    for (size_t k = 0; k < ng; ++k) row << csvNumber(at(e, "g", k));
    if (gamma) row << csvNumber(ch::number(e, "gamma").value_or(std::numeric_limits<double>::quiet_NaN()));
    out += csvLine(row);
  }
  return out;
}

}  // namespace camber::panels
