// TNO .tir property file reader for PAC2002 (see tir_file.hpp for the accepted format).
#include "engine/tires/tir_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

#include "engine/core/errors.hpp"

namespace camber {
namespace {

// ---------------------------------------------------------------------------------------------
// Key tables
// ---------------------------------------------------------------------------------------------

struct NumericKey {
  const char* name;
  double TireProperties::*field;
};

#define CAMBER_TIR_KEY(n) NumericKey{#n, &TireProperties::n}

// Every numeric PAC2002 key, by its TNO name.
const NumericKey kNumericKeys[] = {
    // [MODEL], [DIMENSION], [TIRE_CONDITIONS], [VERTICAL]
    CAMBER_TIR_KEY(LONGVL), CAMBER_TIR_KEY(VXLOW), CAMBER_TIR_KEY(UNLOADED_RADIUS),
    CAMBER_TIR_KEY(WIDTH), CAMBER_TIR_KEY(ASPECT_RATIO), CAMBER_TIR_KEY(RIM_RADIUS),
    CAMBER_TIR_KEY(RIM_WIDTH), CAMBER_TIR_KEY(BOTTOMING_RADIUS), CAMBER_TIR_KEY(IP),
    CAMBER_TIR_KEY(IP_NOM), CAMBER_TIR_KEY(VERTICAL_STIFFNESS), CAMBER_TIR_KEY(VERTICAL_DAMPING),
    CAMBER_TIR_KEY(FNOMIN), CAMBER_TIR_KEY(DREFF), CAMBER_TIR_KEY(BREFF), CAMBER_TIR_KEY(FREFF),
    CAMBER_TIR_KEY(DYNAMIC_STIFFNESS), CAMBER_TIR_KEY(DYNAMIC_DAMPING),
    // ranges
    CAMBER_TIR_KEY(KPUMIN), CAMBER_TIR_KEY(KPUMAX), CAMBER_TIR_KEY(ALPMIN),
    CAMBER_TIR_KEY(ALPMAX), CAMBER_TIR_KEY(CAMMIN), CAMBER_TIR_KEY(CAMMAX),
    CAMBER_TIR_KEY(FZMIN), CAMBER_TIR_KEY(FZMAX),
    // [SCALING_COEFFICIENTS]
    CAMBER_TIR_KEY(LFZO), CAMBER_TIR_KEY(LCX), CAMBER_TIR_KEY(LMUX), CAMBER_TIR_KEY(LEX),
    CAMBER_TIR_KEY(LKX), CAMBER_TIR_KEY(LHX), CAMBER_TIR_KEY(LVX), CAMBER_TIR_KEY(LGAX),
    CAMBER_TIR_KEY(LCY), CAMBER_TIR_KEY(LMUY), CAMBER_TIR_KEY(LEY), CAMBER_TIR_KEY(LKY),
    CAMBER_TIR_KEY(LHY), CAMBER_TIR_KEY(LVY), CAMBER_TIR_KEY(LGAY), CAMBER_TIR_KEY(LKYG),
    NumericKey{"LKG", &TireProperties::LKYG}, NumericKey{"LKYC", &TireProperties::LKYG},
    CAMBER_TIR_KEY(LTR), CAMBER_TIR_KEY(LRES), CAMBER_TIR_KEY(LGAZ), CAMBER_TIR_KEY(LXAL),
    CAMBER_TIR_KEY(LYKA), CAMBER_TIR_KEY(LVYKA), CAMBER_TIR_KEY(LS), CAMBER_TIR_KEY(LSGKP),
    CAMBER_TIR_KEY(LSGAL), CAMBER_TIR_KEY(LGYR), CAMBER_TIR_KEY(LMX), CAMBER_TIR_KEY(LVMX),
    CAMBER_TIR_KEY(LMY), CAMBER_TIR_KEY(LCZ), CAMBER_TIR_KEY(LIP),
    // [LONGITUDINAL_COEFFICIENTS]
    CAMBER_TIR_KEY(PCX1), CAMBER_TIR_KEY(PDX1), CAMBER_TIR_KEY(PDX2), CAMBER_TIR_KEY(PDX3),
    CAMBER_TIR_KEY(PEX1), CAMBER_TIR_KEY(PEX2), CAMBER_TIR_KEY(PEX3), CAMBER_TIR_KEY(PEX4),
    CAMBER_TIR_KEY(PKX1), CAMBER_TIR_KEY(PKX2), CAMBER_TIR_KEY(PKX3), CAMBER_TIR_KEY(PHX1),
    CAMBER_TIR_KEY(PHX2), CAMBER_TIR_KEY(PVX1), CAMBER_TIR_KEY(PVX2), CAMBER_TIR_KEY(RBX1),
    CAMBER_TIR_KEY(RBX2), CAMBER_TIR_KEY(RCX1), CAMBER_TIR_KEY(REX1), CAMBER_TIR_KEY(REX2),
    CAMBER_TIR_KEY(RHX1), CAMBER_TIR_KEY(PTX1), CAMBER_TIR_KEY(PTX2), CAMBER_TIR_KEY(PTX3),
    CAMBER_TIR_KEY(PTX4), CAMBER_TIR_KEY(PPX1), CAMBER_TIR_KEY(PPX2), CAMBER_TIR_KEY(PPX3),
    CAMBER_TIR_KEY(PPX4),
    // [OVERTURNING_COEFFICIENTS]
    CAMBER_TIR_KEY(QSX1), CAMBER_TIR_KEY(QSX2), CAMBER_TIR_KEY(QSX3), CAMBER_TIR_KEY(QSX4),
    CAMBER_TIR_KEY(QSX5), CAMBER_TIR_KEY(QSX6), CAMBER_TIR_KEY(QSX7), CAMBER_TIR_KEY(QSX8),
    CAMBER_TIR_KEY(QSX9), CAMBER_TIR_KEY(QSX10), CAMBER_TIR_KEY(QSX11), CAMBER_TIR_KEY(QPX1),
    // [LATERAL_COEFFICIENTS]
    CAMBER_TIR_KEY(PCY1), CAMBER_TIR_KEY(PDY1), CAMBER_TIR_KEY(PDY2), CAMBER_TIR_KEY(PDY3),
    CAMBER_TIR_KEY(PEY1), CAMBER_TIR_KEY(PEY2), CAMBER_TIR_KEY(PEY3), CAMBER_TIR_KEY(PEY4),
    CAMBER_TIR_KEY(PKY1), CAMBER_TIR_KEY(PKY2), CAMBER_TIR_KEY(PKY3), CAMBER_TIR_KEY(PHY1),
    CAMBER_TIR_KEY(PHY2), CAMBER_TIR_KEY(PHY3), CAMBER_TIR_KEY(PVY1), CAMBER_TIR_KEY(PVY2),
    CAMBER_TIR_KEY(PVY3), CAMBER_TIR_KEY(PVY4), CAMBER_TIR_KEY(RBY1), CAMBER_TIR_KEY(RBY2),
    CAMBER_TIR_KEY(RBY3), CAMBER_TIR_KEY(RCY1), CAMBER_TIR_KEY(REY1), CAMBER_TIR_KEY(REY2),
    CAMBER_TIR_KEY(RHY1), CAMBER_TIR_KEY(RHY2), CAMBER_TIR_KEY(RVY1), CAMBER_TIR_KEY(RVY2),
    CAMBER_TIR_KEY(RVY3), CAMBER_TIR_KEY(RVY4), CAMBER_TIR_KEY(RVY5), CAMBER_TIR_KEY(RVY6),
    CAMBER_TIR_KEY(PTY1), CAMBER_TIR_KEY(PTY2), CAMBER_TIR_KEY(PTY3), CAMBER_TIR_KEY(PPY1),
    CAMBER_TIR_KEY(PPY2), CAMBER_TIR_KEY(PPY3), CAMBER_TIR_KEY(PPY4),
    // [ROLLING_COEFFICIENTS]
    CAMBER_TIR_KEY(QSY1), CAMBER_TIR_KEY(QSY2), CAMBER_TIR_KEY(QSY3), CAMBER_TIR_KEY(QSY4),
    CAMBER_TIR_KEY(QSY5), CAMBER_TIR_KEY(QSY6), CAMBER_TIR_KEY(QSY7), CAMBER_TIR_KEY(QSY8),
    // [ALIGNING_COEFFICIENTS]
    CAMBER_TIR_KEY(QBZ1), CAMBER_TIR_KEY(QBZ2), CAMBER_TIR_KEY(QBZ3), CAMBER_TIR_KEY(QBZ4),
    CAMBER_TIR_KEY(QBZ5), CAMBER_TIR_KEY(QBZ9), CAMBER_TIR_KEY(QBZ10), CAMBER_TIR_KEY(QCZ1),
    CAMBER_TIR_KEY(QDZ1), CAMBER_TIR_KEY(QDZ2), CAMBER_TIR_KEY(QDZ3), CAMBER_TIR_KEY(QDZ4),
    CAMBER_TIR_KEY(QDZ6), CAMBER_TIR_KEY(QDZ7), CAMBER_TIR_KEY(QDZ8), CAMBER_TIR_KEY(QDZ9),
    CAMBER_TIR_KEY(QEZ1), CAMBER_TIR_KEY(QEZ2), CAMBER_TIR_KEY(QEZ3), CAMBER_TIR_KEY(QEZ4),
    CAMBER_TIR_KEY(QEZ5), CAMBER_TIR_KEY(QHZ1), CAMBER_TIR_KEY(QHZ2), CAMBER_TIR_KEY(QHZ3),
    CAMBER_TIR_KEY(QHZ4), CAMBER_TIR_KEY(QPZ1), CAMBER_TIR_KEY(QPZ2), CAMBER_TIR_KEY(SSZ1),
    CAMBER_TIR_KEY(SSZ2), CAMBER_TIR_KEY(SSZ3), CAMBER_TIR_KEY(SSZ4), CAMBER_TIR_KEY(QTZ1),
    CAMBER_TIR_KEY(MBELT),
};

#undef CAMBER_TIR_KEY

// String-valued [MODEL]/[MDI_HEADER] switches that are read but carry no model data.
const char* const kIgnoredStringKeys[] = {"FILE_TYPE", "FILE_FORMAT", "BELT_DYNAMICS",
                                          "CONTACT_MODEL", "LOCAL_SOLVER", "LOCAL_SOLVER_HP"};

// Sections whose KEY = value lines are read; anything else is skipped with a warning.
const char* const kKnownSections[] = {
    "MDI_HEADER", "UNITS", "MODEL", "DIMENSION", "TIRE_CONDITIONS", "VERTICAL",
    "LONG_SLIP_RANGE", "SLIP_ANGLE_RANGE", "SLIP_RANGE", "INCLINATION_ANGLE_RANGE",
    "VERTICAL_FORCE_RANGE", "SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS",
    "OVERTURNING_COEFFICIENTS", "LATERAL_COEFFICIENTS", "ROLLING_COEFFICIENTS",
    "ALIGNING_COEFFICIENTS"};

// The only accepted spellings per [UNITS] key (SI).
struct UnitSpec {
  const char* key;
  std::vector<std::string> accepted;
};
const UnitSpec kUnits[] = {{"LENGTH", {"METER", "METERS", "METRE", "M"}},
                           {"FORCE", {"NEWTON", "N"}},
                           {"ANGLE", {"RADIAN", "RADIANS", "RAD"}},
                           {"MASS", {"KG", "KILOGRAM"}},
                           {"TIME", {"SECOND", "SECONDS", "SEC", "S"}},
                           {"PRESSURE", {"PASCAL", "PA"}}};

const char* const kSiList =
    "only SI units are accepted: LENGTH 'meter', FORCE 'newton', ANGLE 'radian', MASS 'kg', "
    "TIME 'second', PRESSURE 'pascal'";

const char* const kFormatList =
    "accepted formats: PROPERTY_FILE_FORMAT 'PAC2002', or 'MF_05' with FITTYP 6 or 21 "
    "(MF-Tyre 5.x = PAC2002 equations)";

// ---------------------------------------------------------------------------------------------
// Small text helpers
// ---------------------------------------------------------------------------------------------

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\f\v");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(b, e - b + 1);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Cut a line at the first `$` or `!` that is not inside a quoted string.
std::string stripComment(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '$' || c == '!') {
      return line.substr(0, i);
    }
  }
  return line;
}

bool isKeyName(const std::string& k) {
  if (k.empty() || std::isdigit(static_cast<unsigned char>(k[0]))) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// Strict number parse: the whole token must be a finite number (Fortran 'D' exponent allowed).
std::optional<double> parseNumber(std::string s) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  for (char& c : s)
    if (c == 'D' || c == 'd') c = 'e';
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string lineWhere(int line) { return "line " + std::to_string(line); }

std::string numberText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Parser
// ---------------------------------------------------------------------------------------------

struct Value {
  std::string text;  // without quotes
  bool quoted = false;
};

class TirParser {
 public:
  explicit TirParser(std::string file) { p_.file = std::move(file); }

  TireProperties run(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    while (std::getline(in, raw)) {
      ++line_;
      parseLine(raw);
    }
    finish();
    return std::move(p_);
  }

 private:
  TireProperties p_;
  int line_ = 0;
  std::string section_;        // current section name, upper case ("" before the first)
  bool section_known_ = true;  // KEY = value lines before any section are read too
  std::map<std::string, int> seen_;  // key -> line of definition

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(p_.file, lineWhere(line_), what);
  }
  [[noreturn]] void failAt(const std::string& key, const std::string& what) const {
    const auto it = seen_.find(key);
    throw InputError(p_.file, it == seen_.end() ? key : lineWhere(it->second), what);
  }
  void warn(const std::string& what) { p_.warnings.push_back(lineWhere(line_) + ": " + what); }

  // One physical line: comment strip, section header or KEY = value.
  void parseLine(const std::string& raw) {
    const std::string line = trim(stripComment(raw));
    if (line.empty()) return;
    if (line.front() == '[') return parseSection(line);
    if (!section_known_) return;  // data of a skipped section (e.g. [SHAPE] tables)
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      fail("expected 'KEY = value' in section [" + section_ + "], got '" + line + "'");
    const std::string key = upper(trim(line.substr(0, eq)));
    if (!isKeyName(key)) fail("malformed key '" + trim(line.substr(0, eq)) + "' before '='");
    const Value v = parseValue(key, trim(line.substr(eq + 1)));
    const auto [it, fresh] = seen_.emplace(key, line_);
    if (!fresh)
      fail("duplicate key " + key + " (first given at line " + std::to_string(it->second) + ")");
    dispatch(key, v);
  }

  // `[NAME]`: switch section; unknown sections are skipped.
  void parseSection(const std::string& line) {
    if (line.back() != ']' || line.size() < 3) fail("malformed section header '" + line + "'");
    section_ = upper(trim(line.substr(1, line.size() - 2)));
    section_known_ = std::any_of(std::begin(kKnownSections), std::end(kKnownSections),
                                 [&](const char* s) { return section_ == s; });
    if (!section_known_) warn("section [" + section_ + "] is not used by PAC2002; skipped");
  }

  // Quoted string or bare token; a value must not be empty.
  Value parseValue(const std::string& key, const std::string& s) const {
    if (s.empty()) fail("missing value after '=' for key " + key);
    if (s.front() == '\'' || s.front() == '"') {
      if (s.size() < 2 || s.back() != s.front())
        fail("unterminated quoted string for key " + key + ": " + s);
      return {s.substr(1, s.size() - 2), true};
    }
    return {s, false};
  }

  double number(const std::string& key, const Value& v) const {
    if (v.quoted) fail("expected a number for key " + key + ", got the string '" + v.text + "'");
    const auto x = parseNumber(v.text);
    if (!x) fail("malformed number '" + v.text + "' for key " + key);
    return *x;
  }

  int integer(const std::string& key, const Value& v) const {
    const double x = number(key, v);
    if (x != std::floor(x) || std::fabs(x) > 1e6)
      fail("expected an integer for key " + key + ", got '" + v.text + "'");
    return static_cast<int>(x);
  }

  // Route one KEY = value to its field.
  void dispatch(const std::string& key, const Value& v) {
    if (section_ == "UNITS") return unit(key, v);
    if (key == "PROPERTY_FILE_FORMAT") return void(p_.PROPERTY_FILE_FORMAT = upper(v.text));
    if (key == "TYRESIDE") return tyreSide(v);
    if (key == "FE_METHOD") return feMethod(v);
    if (key == "FITTYP") return void(p_.FITTYP = integer(key, v));
    if (key == "USE_MODE") return void(p_.USE_MODE = integer(key, v));
    if (key == "FILE_VERSION") return void(number(key, v));
    for (const char* k : kIgnoredStringKeys)
      if (key == k) return;
    for (const auto& nk : kNumericKeys)
      if (key == nk.name) return void(p_.*nk.field = number(key, v));
    warn("unknown key " + key + " in section [" + section_ + "] ignored");
  }

  // [UNITS]: SI only.
  void unit(const std::string& key, const Value& v) {
    for (const auto& u : kUnits) {
      if (key != u.key) continue;
      const std::string val = upper(v.text);
      if (std::find(u.accepted.begin(), u.accepted.end(), val) == u.accepted.end())
        fail("unit " + key + " = '" + v.text + "' is not supported; " + kSiList);
      return;
    }
    warn("unknown unit key " + key + " in [UNITS] ignored");
  }

  void tyreSide(const Value& v) {
    const std::string s = upper(v.text);
    if (s == "LEFT" || s == "L") {
      p_.TYRESIDE = TireSide::Left;
    } else if (s == "RIGHT" || s == "R") {
      p_.TYRESIDE = TireSide::Right;
    } else {
      fail("TYRESIDE must be 'LEFT' or 'RIGHT', got '" + v.text + "'");
    }
  }

  void feMethod(const Value& v) {
    const std::string s = upper(v.text);
    if (s == "YES")
      fail("FE_METHOD = 'YES' (friction-ellipse combined slip) is not implemented; use 'NO' "
           "(the PAC2002 combined-slip coefficients RBX*, RBY*, ... are used)");
    if (s != "NO") fail("FE_METHOD must be 'YES' or 'NO', got '" + v.text + "'");
  }

  // End of file: required keys, format, value sanity.
  void finish() {
    checkFormat();
    checkRequired();
    checkValues();
    checkUnsupportedTerms();
  }

  void checkFormat() const {
    const std::string& f = p_.PROPERTY_FILE_FORMAT;
    const int t = p_.FITTYP;
    const bool has_t = seen_.count("FITTYP") > 0;
    if (has_t && (t == 61 || t == 62))
      failAt("FITTYP", "FITTYP " + std::to_string(t) + " is Magic Formula 6." +
                           std::to_string(t % 10) +
                           ", which is not implemented (only PAC2002 / MF-Tyre 5.2); " +
                           kFormatList);
    if (has_t && t != 6 && t != 21)
      failAt("FITTYP", "FITTYP " + std::to_string(t) + " is not supported; " + kFormatList);
    if (f.empty() && !has_t)
      failAt("PROPERTY_FILE_FORMAT",
             "the tire model is not stated: neither PROPERTY_FILE_FORMAT nor FITTYP is given; " +
                 std::string(kFormatList));
    if (!f.empty() && f != "PAC2002" && !(f == "MF_05" && has_t))
      failAt("PROPERTY_FILE_FORMAT",
             "PROPERTY_FILE_FORMAT '" + f + "' is not supported; " + kFormatList);
  }

  void checkRequired() const {
    const std::pair<const char*, const char*> required[] = {
        {"UNLOADED_RADIUS", "DIMENSION"}, {"FNOMIN", "VERTICAL"},
        {"VERTICAL_STIFFNESS", "VERTICAL"}};
    for (const auto& [key, sec] : required)
      if (!seen_.count(key))
        throw InputError(p_.file, key,
                         std::string("required key ") + key + " (section [" + sec +
                             "]) is missing");
    // Missing coefficients default to 0, but without these the Magic Formula gives no force at
    // all: a truncated or incomplete file, refused by name rather than run with zero forces.
    const std::pair<const char*, const char*> force_making[] = {
        {"PCX1", "LONGITUDINAL_COEFFICIENTS"}, {"PDX1", "LONGITUDINAL_COEFFICIENTS"},
        {"PKX1", "LONGITUDINAL_COEFFICIENTS"}, {"PCY1", "LATERAL_COEFFICIENTS"},
        {"PDY1", "LATERAL_COEFFICIENTS"},      {"PKY1", "LATERAL_COEFFICIENTS"},
        {"PKY2", "LATERAL_COEFFICIENTS"},      {"QBZ1", "ALIGNING_COEFFICIENTS"}};
    std::string missing, sections;
    for (const auto& [key, sec] : force_making)
      if (!seen_.count(key)) {
        missing += std::string(missing.empty() ? "" : ", ") + key;
        if (sections.find(sec) == std::string::npos) sections += std::string(sections.empty() ? "[" : ", [") + sec + "]";
      }
    if (!missing.empty())
      throw InputError(p_.file, "line " + std::to_string(line_) + " (end of file)",
                       "the coefficients " + missing + " of " + sections +
                           " are missing: without them the tire gives no force (is the file truncated?)");
  }

  void requirePositive(const char* key, double v, const char* unit) const {
    if (!(v > 0)) failAt(key, std::string(key) + " must be > 0 " + unit + ", got " + numberText(v));
  }

  void requireOrdered(const char* lo_key, double lo, const char* hi_key, double hi) const {
    if (!(lo < hi))
      failAt(seen_.count(hi_key) ? hi_key : lo_key,
             std::string(lo_key) + " (" + numberText(lo) + ") must be less than " + hi_key +
                 " (" + numberText(hi) + ")");
  }

  void checkValues() {
    requirePositive("UNLOADED_RADIUS", p_.UNLOADED_RADIUS, "m");
    requirePositive("FNOMIN", p_.FNOMIN, "N");
    requirePositive("VERTICAL_STIFFNESS", p_.VERTICAL_STIFFNESS, "N/m");
    requirePositive("LONGVL", p_.LONGVL, "m/s");
    requirePositive("VXLOW", p_.VXLOW, "m/s");
    requirePositive("LFZO", p_.LFZO, "");
    requirePositive("LMUY", p_.LMUY, "(it divides the trail slope Bt)");
    requirePositive("LCZ", p_.LCZ, "");
    if (p_.VERTICAL_DAMPING < 0)
      failAt("VERTICAL_DAMPING", "VERTICAL_DAMPING must be >= 0 N s/m, got " +
                                     numberText(p_.VERTICAL_DAMPING));
    if (p_.PKY1 != 0 && p_.PKY2 == 0) failAt("PKY2", "PKY2 must be nonzero when PKY1 is given");
    if (p_.FZMIN < 0) failAt("FZMIN", "FZMIN must be >= 0 N, got " + numberText(p_.FZMIN));
    requireOrdered("KPUMIN", p_.KPUMIN, "KPUMAX", p_.KPUMAX);
    requireOrdered("ALPMIN", p_.ALPMIN, "ALPMAX", p_.ALPMAX);
    requireOrdered("CAMMIN", p_.CAMMIN, "CAMMAX", p_.CAMMAX);
    requireOrdered("FZMIN", p_.FZMIN, "FZMAX", p_.FZMAX);
    const int m = p_.USE_MODE;
    if (m != 3 && m != 4 && m != 13 && m != 14)
      failAt("USE_MODE", "USE_MODE " + std::to_string(m) +
                             " is not supported: use 4 (combined slip) or 3 (uncombined); "
                             "13/14 are read as 3/4 without relaxation");
    if (m > 10) p_.warnings.push_back("USE_MODE " + std::to_string(m) +
                                      ": relaxation lengths are not modelled; evaluated as " +
                                      std::to_string(m - 10));
  }

  // Terms of later MF versions that this evaluator does not implement must be inert.
  void checkUnsupportedTerms() const {
    const std::pair<const char*, double> mf61[] = {
        {"QSY5", p_.QSY5}, {"QSY6", p_.QSY6}, {"QSY7", p_.QSY7}, {"QSY8", p_.QSY8}};
    for (const auto& [key, v] : mf61)
      if (v != 0)
        failAt(key, std::string(key) + " = " + numberText(v) +
                        ": MF 6.1 rolling-resistance terms are not implemented (must be 0)");
    const std::pair<const char*, double> pressure[] = {
        {"PPX1", p_.PPX1}, {"PPX2", p_.PPX2}, {"PPX3", p_.PPX3}, {"PPX4", p_.PPX4},
        {"PPY1", p_.PPY1}, {"PPY2", p_.PPY2}, {"PPY3", p_.PPY3}, {"PPY4", p_.PPY4},
        {"QPX1", p_.QPX1}, {"QPZ1", p_.QPZ1}, {"QPZ2", p_.QPZ2}};
    if (p_.IP == p_.IP_NOM) return;  // dpi = 0: pressure terms have no effect
    for (const auto& [key, v] : pressure)
      if (v != 0)
        failAt(key, std::string(key) + " = " + numberText(v) +
                        ": inflation-pressure dependence is not implemented; it is only "
                        "accepted when IP equals IP_NOM");
  }
};

}  // namespace

TireProperties parseTirText(const std::string& text, const std::string& file) {
  return TirParser(file).run(text);
}

TireProperties loadTirFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path.string(), "", "tire property file does not exist");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path.string(), "", "tire property path is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "tire property file cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return parseTirText(text.str(), path.string());
}

}  // namespace camber
