// Tolerant accessors of the results document (see json_access.hpp): absent, null or mistyped
// members read as "absent", never as an exception.
#include "gui/charts/json_access.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace camber::charts {

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
// prefix + (i + 1); appended rather than `"x" + std::to_string(...)`, on which GCC 12 warns
// falsely (-Wrestrict, GCC bug 105329).
std::string numbered(const char* prefix, size_t i) {
  std::string s(prefix);
  s += std::to_string(i + 1);
  return s;
}
}  // namespace

const Json* member(const Json& j, std::string_view key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return nullptr;
  return &*it;
}

const Json* arrayMember(const Json& j, std::string_view key) {
  const Json* m = member(j, key);
  return m && m->is_array() ? m : nullptr;
}

std::optional<double> number(const Json& j, std::string_view key) {
  const Json* m = member(j, key);
  if (!m || !m->is_number()) return std::nullopt;
  return m->get<double>();
}

std::string text(const Json& j, std::string_view key, const std::string& fallback) {
  const Json* m = member(j, key);
  return m && m->is_string() ? m->get<std::string>() : fallback;
}

std::vector<double> numbers(const Json& j, std::string_view key) {
  std::vector<double> v;
  const Json* a = arrayMember(j, key);
  if (!a) return v;
  v.reserve(a->size());
  for (const Json& e : *a) v.push_back(e.is_number() ? e.get<double>() : kNaN);
  return v;
}

std::optional<double> numberAt(const Json& j, std::string_view key, size_t i) {
  const Json* a = arrayMember(j, key);
  if (!a || i >= a->size() || !(*a)[i].is_number()) return std::nullopt;
  return (*a)[i].get<double>();
}

std::optional<bool> boolean(const Json& j, std::string_view key) {
  const Json* m = member(j, key);
  if (!m || !m->is_boolean()) return std::nullopt;
  return m->get<bool>();
}

std::vector<StudyRef> studiesOfKind(const Json& results, std::string_view kind) {
  std::vector<StudyRef> out;
  const Json* studies = arrayMember(results, "studies");
  if (!studies) return out;
  for (size_t i = 0; i < studies->size(); ++i) {
    const Json& s = (*studies)[i];
    if (text(s, "kind") == kind) out.push_back({i, &s});
  }
  return out;
}

bool isFailed(const Json& eval) {
  if (text(eval, "status") == "failed") return true;
  return !arrayMember(eval, "f") && !arrayMember(eval, "psi");
}

bool isFeasible(const Json& eval) {
  if (isFailed(eval)) return false;
  if (auto f = boolean(eval, "feasible")) return *f;
  const Json* g = arrayMember(eval, "g");
  if (!g) return false;
  for (const Json& v : *g)
    if (!v.is_number() || v.get<double>() > 0) return false;
  return true;
}

namespace {
const Json* variable(const Json& results, size_t j) {
  const Json* vars = arrayMember(results, "design_variables");
  if (!vars || j >= vars->size()) return nullptr;
  return &(*vars)[j];
}
}  // namespace

std::string variableName(const Json& results, size_t j) {
  const Json* v = variable(results, j);
  const std::string n = v ? text(*v, "name") : "";
  return n.empty() ? numbered("x", j) : n;
}

std::string variableUnit(const Json& results, size_t j) {
  const Json* v = variable(results, j);
  return v ? text(*v, "unit") : "";
}

size_t variableCount(const Json& results) {
  const Json* vars = arrayMember(results, "design_variables");
  return vars ? vars->size() : 0;
}

std::optional<double> initialX(const Json& results, size_t j) {
  const Json* v = variable(results, j);
  if (!v) return std::nullopt;
  if (auto x = number(*v, "initial_x")) return x;
  const auto b = number(*v, "initial"), lo = number(*v, "lower"), hi = number(*v, "upper");
  if (!b || !lo || !hi || *hi == *lo) return std::nullopt;
  return (*b - *lo) / (*hi - *lo);
}

std::string objectiveName(const Json& results, size_t i) {
  const Json* objs = arrayMember(results, "objectives");
  const std::string n = objs && i < objs->size() ? text((*objs)[i], "name") : "";
  return n.empty() ? numbered("f", i) : n;
}

size_t objectiveCount(const Json& results) {
  const Json* objs = arrayMember(results, "objectives");
  return objs ? objs->size() : 0;
}

std::string prettyUnit(const std::string& unit) {
  if (unit.empty()) return "-";
  std::string out;
  for (size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '^' && i + 1 < unit.size()) {
      const char e = unit[i + 1];
      const char* sup = e == '2' ? "²" : e == '3' ? "³" : e == '4' ? "⁴" : e == '1' ? "¹" : nullptr;
      const bool single = i + 2 >= unit.size() || !std::isdigit(static_cast<unsigned char>(unit[i + 2]));
      if (sup && single) {
        out += sup;
        ++i;
        continue;
      }
    }
    out += unit[i];
  }
  return out;
}

std::string slug(const std::string& s) {
  std::string out;
  bool dash = false;
  for (unsigned char c : s) {
    if (std::isalnum(c) && c < 128) {
      if (dash && !out.empty()) out += '-';
      dash = false;
      out += static_cast<char>(std::tolower(c));
    } else {
      dash = true;
    }
    if (out.size() >= 60) break;
  }
  return out.empty() ? "figure" : out;
}

std::string formatNumber(double v, int digits) {
  if (std::isnan(v)) return "—";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace camber::charts
