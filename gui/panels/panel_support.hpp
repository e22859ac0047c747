#pragma once
// Helpers shared by the panels (internal to gui/panels): placeholder charts, atomic file writes,
// CSV fields, numbers and units as shown, and the text of a design point (EVAL) with units.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <QByteArray>
#include <QString>
#include <QStringList>
#include <QtCharts/QChart>
#include <nlohmann/json.hpp>

class QWidget;

namespace camber::panels {

using Json = nlohmann::json;

// Calls `f` with the new size whenever `w` is resized (an event filter owned by `w`).
void onResize(QWidget* w, std::function<void(QSize)> f);

// An empty chart that says why nothing is drawn (marked: exports refuse it).
QChart* placeholderChart(const QString& text);
bool isPlaceholder(const QChart* chart);

// Writes `bytes` to `path` through QSaveFile: all or nothing. false with the reason in `error`.
bool writeAtomically(const QString& path, const QByteArray& bytes, QString* error);
inline bool fail(QString* error, const QString& why) {
  if (error) *error = why;
  return false;
}

// CSV (RFC 4180): a field quoted when it holds a comma, quote or line break; lines end in \n.
QString csvField(const QString& s);
QString csvLine(const QStringList& fields);
// A number for CSV: 10 significant digits; empty for NaN or infinite.
QString csvNumber(double v);

QString qstr(const std::string& s);
QString unitText(const std::string& unit);  // "m/s^2" -> "m/s²", "" -> "-"
QString num(double v, int digits = 4);      // %.4g, "—" for NaN

// The design values b of an EVAL (its "b", or from "x" and the bounds of results'
// design_variables when "b" is missing); NaN where unknown.
std::vector<double> designValues(const Json& results, const Json& eval);
// The initial design as an EVAL: the first optimize study's "initial" evaluation when there is
// one, else {"x": initial_x, "b": initial} of the design variables (empty when neither is known).
Json initialEval(const Json& results);

// What a hover on a design point shows: `title` and its state (feasible, infeasible, failed with
// the cause), every design variable "name = b unit (x = ...)", every objective
// "name ψ = psi unit (f = ...)" and the constraints g (feasible <= 0).
QString evalTooltip(const Json& results, const Json& eval, const QString& title);
// A state word for an EVAL: "feasible", "infeasible" or "failed".
QString evalState(const Json& eval);

// CSV of EVALs: a first column `label` (one entry per row in `labels`), then status, feasible,
// x, b [unit] of every design variable, psi [unit] and f of every objective, g of every
// constraint, and gamma when an EVAL has one.
QString evalCsv(const Json& results, const std::vector<const Json*>& evals, const QString& labelHeader,
                const QStringList& labels);

}  // namespace camber::panels
