#include "engine/io/json_reader.hpp"

#include <vector>
#include <set>
#include <cmath>
#include <fstream>
#include <sstream>

namespace camber {

namespace {

struct DuplicateKey {
  std::string pointer, key;
};

// Parses `text`, refusing an object that holds a key twice (nlohmann keeps the last one silently).
// A parser callback follows the nesting to name the duplicate's JSON pointer.
nlohmann::json parseRefusingDuplicates(const std::string& text) {
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<Frame> stack;
  auto done = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  auto escape = [](const std::string& k) {  // RFC 6901
    std::string out;
    for (char c : k) {
      if (c == '~') out.append("~0");
      else if (c == '/') out.append("~1");
      else out.push_back(c);
    }
    return out;
  };
  using E = nlohmann::json::parse_event_t;
  nlohmann::json::parser_callback_t cb = [&](int, E event, nlohmann::json& parsed) {
    switch (event) {
      case E::object_start:
      case E::array_start:
        stack.push_back(Frame{event == E::array_start, 0, {}, {}});
        break;
      case E::key: {
        Frame& f = stack.back();
        const std::string k = parsed.get<std::string>();
        if (!f.keys.insert(k).second) {
          std::string ptr;
          for (size_t i = 0; i + 1 < stack.size(); ++i) {
            ptr.push_back('/');
            ptr.append(stack[i].array ? std::to_string(stack[i].index) : escape(stack[i].key));
          }
          ptr.push_back('/');
          ptr.append(escape(k));
          throw DuplicateKey{ptr, k};
        }
        f.key = k;
        break;
      }
      case E::object_end:
      case E::array_end:
        stack.pop_back();
        done();
        break;
      case E::value:
        done();
        break;
    }
    return true;
  };
  return nlohmann::json::parse(text, cb);
}

}  // namespace

nlohmann::json JsonIn::parseFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseText(ss.str(), path);
}

nlohmann::json JsonIn::parseText(const std::string& text, const std::string& path) {
  try {
    return parseRefusingDuplicates(text);
  } catch (const DuplicateKey& d) {
    throw InputError(path, d.pointer, "duplicate key \"" + d.key + "\" (a key may appear once per object; the parser would keep the last)");
  } catch (const nlohmann::json::parse_error& e) {
    // Convert the byte offset into a line and column.
    size_t line = 1, col = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw InputError(path, "line " + std::to_string(line) + ", column " + std::to_string(col),
                     std::string("invalid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406: a number too large for a double (1e999); the parser gives no position.
    throw InputError(path, "", std::string("invalid JSON (a number too large for a double?): ") + e.what());
  }
}

void JsonIn::fail(const std::string& what) const {
  throw InputError(file_, ptr_.empty() ? "/" : ptr_, what);
}

bool JsonIn::has(const std::string& key) const { return j_->is_object() && j_->contains(key); }

JsonIn JsonIn::operator[](const std::string& key) const {
  requireObject();
  auto it = j_->find(key);
  if (it == j_->end()) fail("missing required member \"" + key + "\"");
  return JsonIn(*it, file_, ptr_ + "/" + key);
}

JsonIn JsonIn::at(size_t i) const {
  requireArray();
  if (i >= j_->size()) fail("index " + std::to_string(i) + " out of range");
  return JsonIn((*j_)[i], file_, ptr_ + "/" + std::to_string(i));
}

size_t JsonIn::size() const {
  requireArray();
  return j_->size();
}

void JsonIn::requireObject() const {
  if (!j_->is_object()) fail(std::string("expected an object, found ") + j_->type_name());
}
void JsonIn::requireArray() const {
  if (!j_->is_array()) fail(std::string("expected an array, found ") + j_->type_name());
}

void JsonIn::allowKeys(std::initializer_list<const char*> allowed) const {
  requireObject();
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw InputError(file_, ptr_ + "/" + it.key(),
                       "unknown member \"" + it.key() + "\" (allowed here: " + list + ")");
    }
  }
}

double JsonIn::number() const {
  if (!j_->is_number()) fail(std::string("expected a number, found ") + j_->type_name());
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonIn::positive() const {
  const double v = number();
  if (!(v > 0)) fail("expected a positive number, found " + std::to_string(v));
  return v;
}

std::string JsonIn::string() const {
  if (!j_->is_string()) fail(std::string("expected a string, found ") + j_->type_name());
  return j_->get<std::string>();
}

bool JsonIn::boolean() const {
  if (!j_->is_boolean()) fail(std::string("expected true or false, found ") + j_->type_name());
  return j_->get<bool>();
}

Real JsonIn::real(const Model& m) const {
  if (j_->is_string()) {
    const std::string s = j_->get<std::string>();
    if (s.empty()) fail("expected a number, a parameter reference \"$name\" or an expression of parameters, found an empty string");
    ExprPtr e;
    try {
      e = parseExpression(s, [&m](const std::string& n) { return m.findParameter(n); });
    } catch (const ExpressionError& err) {
      fail("in the expression \"" + s + "\" " + err.what());
    }
    std::vector<double> values;
    for (const Parameter& p : m.parameters) values.push_back(p.value);
    const double v = evaluate(*e, values);
    if (!std::isfinite(v)) fail("the expression \"" + s + "\" has no finite value at the parameters' values (" + std::to_string(v) + ")");
    if (e->op == Expr::Op::Param) return Real{v, e->param, nullptr};
    if (e->op == Expr::Op::Const) return Real{v, -1, nullptr};
    return Real{v, -1, e};
  }
  if (!j_->is_number())
    fail(std::string("expected a number, a parameter reference \"$name\" or an expression of parameters, found ") + j_->type_name());
  return Real{number(), -1, nullptr};
}

Real3 JsonIn::real3(const Model& m) const {
  requireArray();
  if (j_->size() != 3) fail("expected an array of 3 numbers [x, y, z], found " + std::to_string(j_->size()) + " elements");
  return {at(0).real(m), at(1).real(m), at(2).real(m)};
}

double JsonIn::constant(const Model* m) const {
  if (m && j_->is_string()) return real(*m).value;
  return number();
}

Eigen::Vector3d JsonIn::vec3(const Model* m) const {
  requireArray();
  if (j_->size() != 3) fail("expected an array of 3 numbers [x, y, z], found " + std::to_string(j_->size()) + " elements");
  return {at(0).constant(m), at(1).constant(m), at(2).constant(m)};
}

Eigen::Vector3d JsonIn::unitVec3(const Model* m) const {
  const Eigen::Vector3d v = vec3(m);
  if (v.norm() < 1e-12) fail("expected a non-zero direction vector");
  return v.normalized();
}

}  // namespace camber
