// index.html (see html.hpp): one function per section, tables from small helpers; every string
// from the results document goes through escapeHtml.
#include "gui/report/html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "gui/charts/json_access.hpp"

namespace camber::report {

using charts::arrayMember;
using charts::boolean;
using charts::member;
using charts::number;
using charts::numberAt;
using charts::numbers;
using charts::text;
using Json = nlohmann::json;

std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #222; margin: 2em auto; max-width: 1060px;
       padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { font-size: 1.35em; border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 2em; }
h3 { font-size: 1.1em; margin-top: 1.4em; }
table { border-collapse: collapse; margin: 0.6em 0 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #eef3f8; text-align: left; }
td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts th { background: #f6f6f6; font-weight: normal; color: #555; }
.meta { color: #555; font-size: 0.92em; }
.bad { color: #b00; }
.good { color: #070; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.92em; color: #444; margin-top: 0.3em; }
code { font-size: 0.95em; }
nav ul { columns: 2; }
.frames { display: grid; grid-template-columns: repeat(auto-fill, minmax(320px, 1fr)); gap: 0.8em; }
.frames figure { margin: 0; }
)css";

std::string e(const std::string& s) { return escapeHtml(s); }

// Numbers: at least 5 significant digits, all integer digits up to 1e7 (555555, not 5.5556e+05).
std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "—" : (v > 0 ? "∞" : "−∞");
  int digits = 5;
  const double a = std::abs(v);
  if (a >= 1e-3 && a < 1e7) digits = std::max(5, static_cast<int>(std::floor(std::log10(a))) + 1);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string num(std::optional<double> v) { return v ? num(*v) : "—"; }
std::string withUnit(std::optional<double> v, const std::string& unit) {
  if (!v) return "—";
  return num(*v) + (unit.empty() || unit == "-" ? "" : " " + e(charts::prettyUnit(unit)));
}
// A vector member as "(a, b, ...)" with `digits` significant digits; "—" when absent.
std::string vec(const Json& j, std::string_view key, int digits = 4) {
  const Json* a = arrayMember(j, key);
  if (!a) return "—";
  std::string s = "(";
  for (size_t i = 0; i < a->size(); ++i) {
    if (i) s += ", ";
    s += (*a)[i].is_number() ? charts::formatNumber((*a)[i].get<double>(), digits) : "—";
  }
  return s + ")";
}
// A vector cell: kept on one line (right-aligned) when short, left to wrap when long.
std::string numeric(const std::string& html);
std::string vcell(const Json& j, std::string_view key, int digits = 4) {
  const Json* a = arrayMember(j, key);
  const std::string v = vec(j, key, digits);
  return a && a->size() <= 4 ? numeric(v) : v;
}
std::string unitHeader(const std::string& unit) { return " [" + e(charts::prettyUnit(unit)) + "]"; }

struct Table {
  std::vector<std::string> head;               // HTML
  std::vector<std::vector<std::string>> rows;  // HTML; a cell starting with '\x01' is numeric
};
std::string numeric(const std::string& html) { return "\x01" + html; }

std::string render(const Table& t) {
  std::string s = "<table>\n<tr>";
  for (const std::string& h : t.head) s += "<th>" + h + "</th>";
  s += "</tr>\n";
  for (const auto& row : t.rows) {
    s += "<tr>";
    for (const std::string& c : row)
      s += !c.empty() && c[0] == '\x01' ? "<td class=\"n\">" + c.substr(1) + "</td>" : "<td>" + c + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string facts(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string s = "<table class=\"facts\">\n";
  for (const auto& [k, v] : rows)
    if (!v.empty()) s += "<tr><th>" + k + "</th><td>" + v + "</td></tr>\n";
  return s + "</table>\n";
}

std::string yesNo(std::optional<bool> b) {
  if (!b) return "—";
  return *b ? "<span class=\"good\">yes</span>" : "<span class=\"bad\">no</span>";
}
std::string seconds(const Json& j) { return number(j, "seconds") ? num(*number(j, "seconds")) + " s" : ""; }
std::string count(const Json& j, std::string_view key) {
  auto v = number(j, key);
  return v ? num(*v) : "";
}

std::string status(const Json& eval) {
  if (charts::isFailed(eval)) {
    const std::string cause = text(eval, "cause");
    return "<span class=\"bad\">failed</span>" + (cause.empty() ? "" : ": " + e(cause));
  }
  return charts::isFeasible(eval) ? "<span class=\"good\">feasible</span>" : "<span class=\"bad\">infeasible</span>";
}

// Columns describing an evaluation in the point tables: x, b per variable (a vector beyond four
// variables), psi per objective with its unit, f, the largest constraint value and the status.
struct EvalColumns {
  const Json& results;
  size_t nv, no;
  explicit EvalColumns(const Json& r) : results(r), nv(charts::variableCount(r)), no(charts::objectiveCount(r)) {}
  std::vector<std::string> head() const {
    std::vector<std::string> h{"x (normalised)"};
    if (nv <= 4)
      for (size_t j = 0; j < nv; ++j) h.push_back(e(charts::variableName(results, j)) + unitHeader(charts::variableUnit(results, j)));
    else
      h.push_back("b (SI units)");
    for (size_t i = 0; i < no; ++i) h.push_back("ψ " + e(charts::objectiveName(results, i)) + unitHeader(objectiveUnit(i)));
    h.insert(h.end(), {"f", "max g", "status"});
    return h;
  }
  std::vector<std::string> cells(const Json& eval) const {
    std::vector<std::string> c{vcell(eval, "x", 4)};
    if (nv <= 4)
      for (size_t j = 0; j < nv; ++j) c.push_back(numeric(num(numberAt(eval, "b", j))));
    else
      c.push_back(vcell(eval, "b", 4));
    for (size_t i = 0; i < no; ++i) c.push_back(numeric(num(numberAt(eval, "psi", i))));
    c.push_back(vcell(eval, "f", 4));
    const std::vector<double> g = numbers(eval, "g");
    std::optional<double> gmax;
    for (double v : g)
      if (std::isfinite(v)) gmax = gmax ? std::max(*gmax, v) : v;
    c.push_back(numeric(num(gmax)));
    c.push_back(status(eval));
    return c;
  }
  std::string objectiveUnit(size_t i) const {
    const Json* objs = arrayMember(results, "objectives");
    return objs && i < objs->size() ? text((*objs)[i], "unit") : "";
  }
};

std::string figureHtml(const RenderedFigure& f, size_t number, int width, int height) {
  const std::string png = "figures/" + f.file + ".png", svg = "figures/" + f.file + ".svg";
  return "<figure id=\"fig-" + f.file + "\"><a href=\"" + svg + "\"><img src=\"" + png + "\" width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" alt=\"" + e(f.caption) +
         "\"></a>\n<figcaption>Figure " + std::to_string(number) + ". " + e(f.caption) + " (<a href=\"" + svg +
         "\">SVG</a>)</figcaption></figure>\n";
}

std::string sweepSection(const Json& results, const Json& s) {
  std::string h = facts({{"sample", e(text(s, "sample"))}, {"time", seconds(s)}});
  const Json* pts = arrayMember(s, "points");
  size_t total = pts ? pts->size() : 0, ok = 0, feasible = 0;
  if (pts)
    for (const Json& p : *pts) {
      ok += !charts::isFailed(p);
      feasible += charts::isFeasible(p);
    }
  const Json* counts = member(s, "counts");
  auto c = [&](const char* key, size_t fallback) {
    auto v = counts ? number(*counts, key) : std::nullopt;
    return numeric(num(v ? *v : static_cast<double>(fallback)));
  };
  h += "<h3>Points</h3>\n" + render({{"total", "evaluated (ok)", "failed", "feasible", "infeasible"},
                                     {{c("total", total), c("ok", ok), c("failed", total - ok), c("feasible", feasible),
                                       numeric(num(static_cast<double>(ok - feasible)))}}});
  if (!counts) h += "<p class=\"meta\">Counted from the points (the study gives no \"counts\").</p>\n";
  const Json* nd = arrayMember(s, "nondominated");
  if (nd && pts && !nd->empty()) {
    EvalColumns cols(results);
    Table t{{"index"}, {}};
    for (const std::string& x : cols.head()) t.head.push_back(x);
    for (const Json& k : *nd) {
      if (!k.is_number_unsigned() || k.get<size_t>() >= pts->size()) continue;
      std::vector<std::string> row{numeric(std::to_string(k.get<size_t>()))};
      for (std::string& x : cols.cells((*pts)[k.get<size_t>()])) row.push_back(std::move(x));
      t.rows.push_back(std::move(row));
    }
    h += "<h3>Non-dominated feasible points (" + std::to_string(t.rows.size()) + ")</h3>\n" + render(t);
  }
  if (pts && ok < total) {
    Table t{{"index", "x (normalised)", "cause"}, {}};
    size_t shown = 0;
    for (size_t i = 0; i < pts->size() && shown < 10; ++i)
      if (charts::isFailed((*pts)[i])) {
        t.rows.push_back({numeric(std::to_string(i)), vcell((*pts)[i], "x"), e(text((*pts)[i], "cause", "—"))});
        ++shown;
      }
    h += "<h3>Failed points</h3>\n" + render(t);
    if (total - ok > shown) h += "<p class=\"meta\">and " + std::to_string(total - ok - shown) + " more.</p>\n";
  }
  return h;
}

std::string optimizeSection(const Json& results, const Json& s) {
  std::string h = facts({{"mode", e(text(s, "mode"))},
                         {"algorithm", e(text(s, "algorithm"))},
                         {"gradients", e(text(s, "gradients"))},
                         {"result", e(text(s, "result"))},
                         {"evaluations", count(s, "evaluations")},
                         {"iterations", count(s, "iterations")},
                         {"simulations", count(s, "simulations")},
                         {"time", seconds(s)}});
  const Json* init = member(s, "initial");
  const Json* opt = member(s, "optimum");
  if (!init && !opt) return h;
  static const Json kNone = Json::object();
  const Json& a = init ? *init : kNone;
  const Json& b = opt ? *opt : kNone;
  Table t{{"quantity", "initial", "optimum", "change"}, {}};
  auto row = [&](const std::string& name, const std::string& key, size_t i, const std::string& unit, bool relative) {
    const auto va = numberAt(a, key, i), vb = numberAt(b, key, i);
    std::string change = "—";
    if (va && vb) {
      change = withUnit(*vb - *va, unit);
      if (relative && *va != 0) change += " (" + charts::formatNumber(100 * (*vb - *va) / std::abs(*va), 3) + " %)";
    }
    t.rows.push_back({name, numeric(withUnit(va, unit)), numeric(withUnit(vb, unit)), numeric(change)});
  };
  const size_t nv = charts::variableCount(results), no = charts::objectiveCount(results);
  for (size_t j = 0; j < nv; ++j) row(e(charts::variableName(results, j)) + " (b)", "b", j, charts::variableUnit(results, j), true);
  for (size_t j = 0; j < nv; ++j) row(e(charts::variableName(results, j)) + " (x, normalised)", "x", j, "", false);
  const Json* objs = arrayMember(results, "objectives");
  for (size_t i = 0; i < no; ++i)
    row("ψ " + e(charts::objectiveName(results, i)), "psi", i, objs ? text((*objs)[i], "unit") : "", true);
  for (size_t i = 0; i < no; ++i) row("f " + e(charts::objectiveName(results, i)) + " (normalised)", "f", i, "", false);
  const Json* cons = arrayMember(results, "constraints");
  const size_t ng = std::max(numbers(a, "g").size(), numbers(b, "g").size());
  for (size_t k = 0; k < ng; ++k) {
    std::string name = "g" + std::to_string(k + 1), unit;
    if (cons && k < cons->size()) {
      name = "g " + text((*cons)[k], "name", name);
      const std::string man = text((*cons)[k], "maneuver");
      if (!man.empty()) name += ", " + man;
      unit = text((*cons)[k], "unit");
    }
    row(e(name) + " (≤ 0 feasible)", "g", k, unit, false);
  }
  t.rows.push_back({"γ", numeric(num(number(a, "gamma"))), numeric(num(number(b, "gamma"))), ""});
  t.rows.push_back({"status", init ? status(a) : "—", opt ? status(b) : "—", ""});
  return h + "<h3>Initial design and optimum</h3>\n" + render(t);
}

std::string paretoSection(const Json& results, const Json& s, bool frontWithSweep) {
  const Json* pts = arrayMember(s, "points");
  std::string h = facts({{"method", e(text(s, "method"))},
                         {"points", pts ? std::to_string(pts->size()) : ""},
                         {"time", seconds(s)}});
  if (frontWithSweep) h += "<p>The front is drawn in the objective-space figure of the sweep.</p>\n";
  if (!pts || pts->empty()) return h;
  EvalColumns cols(results);
  Table t{{"#", "ε"}, {}};
  for (const std::string& x : cols.head()) t.head.push_back(x);
  for (size_t i = 0; i < pts->size(); ++i) {
    const Json& p = (*pts)[i];
    const Json* eps = member(p, "epsilon");
    std::string ecell = "—";
    if (eps && eps->is_number()) ecell = num(eps->get<double>());
    else if (eps && eps->is_array()) ecell = vec(p, "epsilon");
    std::vector<std::string> row{numeric(std::to_string(i + 1)), numeric(ecell)};
    for (std::string& x : cols.cells(p)) row.push_back(std::move(x));
    t.rows.push_back(std::move(row));
  }
  return h + "<h3>Points along the front</h3>\n" + render(t);
}

std::string multistartSection(const Json& s) {
  const Json* runs = arrayMember(s, "runs");
  const auto agreesFlag = boolean(s, "agrees_with_sweep");
  const std::string agrees = agreesFlag ? yesNo(agreesFlag) : "not checked (no sweep)";
  auto best = number(s, "best");
  std::string h = facts({{"runs", runs ? std::to_string(runs->size()) : ""},
                         {"best run", best ? "#" + num(*best + 1) : ""},
                         {"best agrees with the sweep", agrees},
                         {"time", seconds(s)}});
  if (runs && !runs->empty()) {
    Table t{{"run", "start x", "end x", "end f", "γ", "evaluations", "result", "cluster", "status"}, {}};
    static const Json kNone = Json::object();
    for (size_t i = 0; i < runs->size(); ++i) {
      const Json& r = (*runs)[i];
      const Json* st = member(r, "start");
      const Json* en = member(r, "end");
      const Json& end = en ? *en : kNone;
      std::string id = std::to_string(i + 1);
      const auto c = number(r, "cluster");
      const std::string cluster = c ? num(*c + 1) : "—";
      if (best && *best == static_cast<double>(i)) id += " (best)";
      t.rows.push_back({numeric(id), st ? vcell(*st, "x") : "—", vcell(end, "x"), vcell(end, "f"),
                        numeric(num(number(end, "gamma"))), numeric(num(number(r, "evaluations"))),
                        e(text(r, "result", "—")), numeric(cluster), en ? status(end) : "—"});
    }
    h += "<h3>Runs</h3>\n" + render(t) + "<p class=\"meta\">Runs and clusters are numbered from 1.</p>\n";
  }
  if (const Json* cl = arrayMember(s, "clusters"); cl && !cl->empty()) {
    Table t{{"cluster", "x", "f", "γ", "runs"}, {}};
    for (size_t k = 0; k < cl->size(); ++k) {
      const Json& c = (*cl)[k];
      std::string members = "—";
      if (const Json* rs = arrayMember(c, "runs")) {
        members.clear();
        for (const Json& r : *rs) {
          if (!members.empty()) members += ", ";
          members += r.is_number() ? num(r.get<double>() + 1) : "?";
        }
      } else if (auto n = number(c, "runs")) {
        members = num(*n);
      }
      t.rows.push_back({numeric(std::to_string(k + 1)), vcell(c, "x"), vcell(c, "f"), numeric(num(number(c, "gamma"))), members});
    }
    h += "<h3>Clusters of the end points</h3>\n" + render(t);
  }
  return h;
}

std::string sensitivitySection(const Json& s, size_t top) {
  std::string h = facts({{"time", seconds(s)}});
  const Json* ms = arrayMember(s, "maneuvers");
  for (size_t m = 0; ms && m < ms->size(); ++m) {
    const Json& man = (*ms)[m];
    h += "<h3>" + e(text(man, "maneuver", "maneuver " + std::to_string(m + 1))) + "</h3>\n";
    const Json* ranking = arrayMember(man, "ranking");
    if (!ranking || ranking->empty()) {
      h += "<p>No ranking.</p>\n";
      continue;
    }
    std::vector<const Json*> rows;
    for (const Json& r : *ranking) rows.push_back(&r);
    std::stable_sort(rows.begin(), rows.end(), [](const Json* a, const Json* b) {
      return std::abs(number(*a, "normalised").value_or(-1)) > std::abs(number(*b, "normalised").value_or(-1));
    });
    // y: the ranked channel (a joint coordinate for the paper's Table 2), in its own unit.
    Table t{{"rank", "parameter", "parameter unit", "normalised max |∂y/∂x|", "raw ∂y/∂b", "channel y", "unit of y",
             "at t [s]", "relative (b/|y|) ∂y/∂b"},
            {}};
    for (size_t i = 0; i < rows.size() && i < top; ++i) {
      const Json& r = *rows[i];
      const std::string yu = text(r, "channel_unit", "m or rad");
      t.rows.push_back({numeric(std::to_string(i + 1)), e(text(r, "name", "—")), e(charts::prettyUnit(text(r, "unit"))),
                        numeric(num(number(r, "normalised"))), numeric(num(number(r, "raw"))),
                        e(text(r, "coordinate", "—")), e(charts::prettyUnit(yu)), numeric(num(number(r, "time"))),
                        numeric(num(number(r, "relative")))});
    }
    h += render(t);
    if (rows.size() > top)
      h += "<p class=\"meta\">Top " + std::to_string(top) + " of " + std::to_string(rows.size()) + " parameters.</p>\n";
  }
  return h;
}

// The frames of the maneuvers ("frames" of docs/results-format.md, rendered by `camber run`
// off screen): one grid of images per maneuver, with the time of each.
std::string framesSection(const Json& results) {
  const Json* frames = arrayMember(results, "frames");
  if (!frames || frames->empty()) return "";
  std::string h = "<h2 id=\"frames\">3D frames</h2>\n";
  h += "<p class=\"meta\">Each maneuver at the initial design, frames evenly spaced over the run (figures/frame-*.png).</p>\n";
  std::string current;
  bool open = false;
  std::vector<std::string> errors;
  for (const Json& f : *frames) {
    if (!f.is_object()) continue;
    const std::string man = text(f, "maneuver", "maneuver");
    if (member(f, "error")) {
      errors.push_back(man + ": " + text(f, "error"));
      continue;
    }
    if (!open || man != current) {
      if (open) h += "</div>\n";
      std::string about = text(f, "camera", "chase") + " camera";
      if (boolean(f, "forces").value_or(false)) {
        const auto scale = number(f, "arrow_newtons_per_metre");
        about += ", tire forces as arrows" + (scale && *scale > 0 ? " (1 m = " + num(*scale / 1000.0) + " kN)" : std::string());
      }
      h += "<h3>" + e(man) + "</h3>\n<p class=\"meta\">" + e(about) + "</p>\n<div class=\"frames\">\n";
      current = man;
      open = true;
    }
    const std::string file = text(f, "file");
    const auto t = number(f, "t");
    const std::string caption = "t = " + (t ? num(*t) : std::string("?")) + " s";
    const auto w = number(f, "width"), hh = number(f, "height");
    h += "<figure><a href=\"" + e(file) + "\"><img src=\"" + e(file) + "\" alt=\"" + e(man + ", " + caption) + "\"" +
         (w && hh ? " width=\"" + std::to_string(static_cast<long>(*w)) + "\" height=\"" + std::to_string(static_cast<long>(*hh)) + "\"" : std::string()) +
         "></a><figcaption>" + e(caption) + "</figcaption></figure>\n";
  }
  if (open) h += "</div>\n";
  if (!errors.empty()) {
    h += "<p class=\"bad\">Frames not rendered:</p>\n<ul>\n";
    for (const std::string& m : errors) h += "<li>" + e(m) + "</li>\n";
    h += "</ul>\n";
  }
  return h;
}

}  // namespace

std::string reportHtml(const Json& results, const std::vector<RenderedFigure>& figures,
                       const std::vector<std::string>& skipped, int width, int height, size_t top) {
  const Json* project = member(results, "project");
  static const Json kNone = Json::object();
  const Json& proj = project ? *project : kNone;
  const std::string name = text(proj, "name", "(unnamed project)");
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Camber report: " + e(name) +
       "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  h += "<h1>Camber report: " + e(name) + "</h1>\n";
  h += facts({{"project file", "<code>" + e(text(proj, "file", "—")) + "</code>"},
              {"project hash", "<code>" + e(text(proj, "hash", "—")) + "</code>"},
              {"results format", e(text(results, "format"))},
              {"Camber version", e(text(results, "camber_version"))},
              {"normalisation of the objectives", e(text(results, "normalisation"))},
              {"failed evaluations (all studies)", count(results, "failures")},
              {"wall time of the run", seconds(results)}});

  const Json* studies = arrayMember(results, "studies");
  // Contents.
  h += "<nav><ul>\n<li><a href=\"#design\">Design variables, objectives, constraints</a></li>\n";
  for (size_t i = 0; studies && i < studies->size(); ++i)
    h += "<li><a href=\"#study-" + std::to_string(i) + "\">" + e(text((*studies)[i], "kind")) + ": " +
         e(text((*studies)[i], "name", "study " + std::to_string(i + 1))) + "</a></li>\n";
  if (arrayMember(results, "runs")) h += "<li><a href=\"#runs\">Time histories</a></li>\n";
  if (const Json* fr = arrayMember(results, "frames"); fr && !fr->empty()) h += "<li><a href=\"#frames\">3D frames</a></li>\n";
  h += "</ul></nav>\n";

  // Design variables, objectives, constraints.
  h += "<h2 id=\"design\">Design variables</h2>\n";
  if (const Json* vars = arrayMember(results, "design_variables"); vars && !vars->empty()) {
    Table t{{"#", "name", "unit", "lower", "upper", "initial b0", "initial x0", "description"}, {}};
    for (size_t j = 0; j < vars->size(); ++j) {
      const Json& v = (*vars)[j];
      t.rows.push_back({numeric(std::to_string(j + 1)), e(charts::variableName(results, j)),
                        e(charts::prettyUnit(text(v, "unit"))), numeric(num(number(v, "lower"))),
                        numeric(num(number(v, "upper"))), numeric(num(number(v, "initial"))),
                        numeric(num(charts::initialX(results, j))), e(text(v, "description"))});
    }
    h += render(t) + "<p class=\"meta\">Normalised design x = (b − lower) / (upper − lower), in [0, 1].</p>\n";
  } else {
    h += "<p>None listed.</p>\n";
  }
  h += "<h2>Objectives</h2>\n";
  if (const Json* objs = arrayMember(results, "objectives"); objs && !objs->empty()) {
    Table t{{"#", "name", "maneuver", "unit", "ψ(b0)", "scale", "description"}, {}};
    for (size_t i = 0; i < objs->size(); ++i) {
      const Json& o = (*objs)[i];
      const std::string unit = text(o, "unit");
      t.rows.push_back({numeric(std::to_string(i)), e(charts::objectiveName(results, i)), e(text(o, "maneuver")),
                        e(charts::prettyUnit(unit)), numeric(withUnit(number(o, "initial"), unit)),
                        numeric(withUnit(number(o, "scale"), unit)), e(text(o, "description"))});
    }
    h += render(t) + "<p class=\"meta\">Normalised objectives f (normalisation \"" +
         e(text(results, "normalisation", "—")) + "\"; with \"initial\", f = (ψ − ψ(b0)) / |ψ(b0)|) are minimised.</p>\n";
  } else {
    h += "<p>None listed.</p>\n";
  }
  if (const Json* cons = arrayMember(results, "constraints"); cons && !cons->empty()) {
    h += "<h2>Constraints</h2>\n";
    Table t{{"#", "name", "maneuver", "unit", "description"}, {}};
    for (size_t k = 0; k < cons->size(); ++k) {
      const Json& c = (*cons)[k];
      t.rows.push_back({numeric(std::to_string(k + 1)), e(text(c, "name")), e(text(c, "maneuver")),
                        e(charts::prettyUnit(text(c, "unit"))), e(text(c, "description"))});
    }
    h += render(t) + "<p class=\"meta\">Feasible when g ≤ 0.</p>\n";
  }

  // Studies, each with its figures.
  size_t figureNumber = 0;
  auto figuresOf = [&](long study) {
    std::string s;
    for (size_t k = 0; k < figures.size(); ++k)
      if (figures[k].study == study) {
        s += figureHtml(figures[k], k + 1, width, height);
        ++figureNumber;
      }
    return s;
  };
  const bool haveSweep = !charts::studiesOfKind(results, "sweep").empty();
  if (!studies || studies->empty()) h += "<h2>Studies</h2>\n<p>No studies in this results file.</p>\n";
  for (size_t i = 0; studies && i < studies->size(); ++i) {
    const Json& s = (*studies)[i];
    const std::string kind = text(s, "kind");
    h += "<h2 id=\"study-" + std::to_string(i) + "\">" + e(kind) + ": " +
         e(text(s, "name", "study " + std::to_string(i + 1))) + "</h2>\n";
    if (kind == "sweep") h += sweepSection(results, s);
    else if (kind == "optimize") h += optimizeSection(results, s);
    else if (kind == "pareto") h += paretoSection(results, s, haveSweep);
    else if (kind == "multistart") h += multistartSection(s);
    else if (kind == "sensitivity") h += sensitivitySection(s, top);
    else h += "<p>A study of kind \"" + e(kind) + "\", which this report does not know: no tables or figures.</p>\n";
    h += figuresOf(static_cast<long>(i));
  }
  if (arrayMember(results, "runs")) {
    h += "<h2 id=\"runs\">Time histories</h2>\n";
    const std::string runs = figuresOf(-1);
    h += runs.empty() ? "<p>No run could be drawn.</p>\n" : runs;
  }
  h += framesSection(results);
  if (!skipped.empty()) {
    h += "<h2>Figures not drawn</h2>\n<ul>\n";
    for (const std::string& s : skipped) h += "<li>" + e(s) + "</li>\n";
    h += "</ul>\n";
  }
  h += "<p class=\"meta\">" + std::to_string(figureNumber) +
       " figures; PNG and SVG in figures/. Written by Camber's report from results.json.</p>\n</body>\n</html>\n";
  return h;
}

}  // namespace camber::report
