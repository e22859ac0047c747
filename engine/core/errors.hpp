#pragma once
// Error types shared by every engine layer.
//
// InputError: bad user input (model file, project, .tir file, command-line value). The message
// names the file, the location inside it (a JSON pointer such as /bodies/3/mass, or a line
// number) and what was expected, so the user can fix the input without reading code.
// NumericalError: a computation that failed (integrator, position problem, equilibrium), with the
// simulated time at which it failed and the cause.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace camber {

// Compact number formatting for messages (%g, 6 significant digits).
inline std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// User text echoed in a message with control characters and non-ASCII bytes as \xNN, so that a
// message never carries raw input bytes to the terminal; at most 80 characters kept.
inline std::string escapeForMessage(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < 80; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out.append(buf);
    }
  }
  if (text.size() > 80) out.append("...");
  return out;
}

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, std::string what)
      : std::runtime_error(compose(file, where, what)),
        file_(std::move(file)), where_(std::move(where)) {}
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  static std::string compose(const std::string& file, const std::string& where,
                             const std::string& what) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!where.empty()) s += ": " + where;
    return s + ": " + what;
  }
  std::string file_, where_;
};

class NumericalError : public std::runtime_error {
 public:
  NumericalError(double time, const std::string& cause)
      : std::runtime_error("at t = " + formatNumber(time) + " s: " + cause), time_(time) {}
  double time() const { return time_; }

 private:
  double time_;
};

}  // namespace camber
