#pragma once
// Command-line helpers shared by the subcommands.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/core/errors.hpp"

namespace camber::app {

// "a,b,,c" -> {"a", "b", "c"} (empty items dropped), for --params, --channel, --steps.
inline std::vector<std::string> splitCommaList(const std::string& s) {
  std::vector<std::string> out;
  size_t a = 0;
  while (true) {
    const size_t b = s.find(',', a);
    std::string item = s.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (!item.empty()) out.push_back(std::move(item));
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

// "NAME=VALUE" pairs (SI values) for --set.
inline std::map<std::string, double> parseSets(const std::vector<std::string>& sets) {
  std::map<std::string, double> out;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("", "--set " + s, "expected NAME=VALUE");
    try {
      size_t used = 0;
      const double v = std::stod(s.substr(eq + 1), &used);
      if (used != s.size() - eq - 1) throw std::invalid_argument("trailing");
      if (!std::isfinite(v)) throw std::invalid_argument("not finite");
      out[s.substr(0, eq)] = v;
    } catch (const std::exception&) {
      throw InputError("", "--set " + s, "the value after '=' is not a finite number (SI units)");
    }
  }
  return out;
}

// Validators for numeric options: NaN and infinities are never a value (CLI11's PositiveNumber
// lets NaN through, since NaN <= 0 is false).
inline CLI::Validator finiteValidator(const char* what, bool (*ok)(double)) {
  return CLI::Validator(
      [what, ok](std::string& text) -> std::string {
        try {
          size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v) && ok(v)) return "";
        } catch (const std::exception&) {
        }
        return std::string("expected ") + what + ", found '" + escapeForMessage(text) + "'";
      },
      what);
}
inline const CLI::Validator kFinite = finiteValidator("a finite number", [](double) { return true; });
inline const CLI::Validator kFinitePositive = finiteValidator("a finite positive number", [](double v) { return v > 0; });
inline const CLI::Validator kFiniteNonNegative =
    finiteValidator("a finite number >= 0", [](double v) { return v >= 0; });

}  // namespace camber::app
