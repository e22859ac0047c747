#pragma once
// Validating access to a JSON document: every read knows its JSON pointer, so every error
// names the file, the pointer (e.g. /bodies/2/mass) and what was expected.
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/errors.hpp"
#include "engine/model/model.hpp"

namespace camber {

class JsonIn {
 public:
  JsonIn(const nlohmann::json& j, std::string file, std::string ptr = "")
      : j_(&j), file_(std::move(file)), ptr_(std::move(ptr)) {}
  // Parse a file (InputError with the line and column when it is not valid JSON).
  static nlohmann::json parseFile(const std::string& path);
  // The same for text in memory; `path` names it in messages.
  static nlohmann::json parseText(const std::string& text, const std::string& path);

  const nlohmann::json& json() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return ptr_; }
  [[noreturn]] void fail(const std::string& what) const;

  bool has(const std::string& key) const;
  JsonIn operator[](const std::string& key) const;  // required member
  JsonIn at(size_t i) const;
  size_t size() const;  // array size (requires an array)
  // Object check: fails on members not in `allowed`, naming them and the allowed set.
  void allowKeys(std::initializer_list<const char*> allowed) const;
  void requireObject() const;
  void requireArray() const;

  double number() const;
  double positive() const;
  std::string string() const;
  bool boolean() const;
  // A number, "$name" referring to a declared parameter, or an expression of parameters
  // ("$track / 2 + 0.1", engine/model/expression.hpp); differentiated with respect to them.
  Real real(const Model& m) const;
  Real3 real3(const Model& m) const;
  // Constant geometry (shapes, tire centres, measuring points): numbers, "$name" or
  // expressions, taken at load time (not hardpoints: they do not follow later parameter
  // changes). Model pointer may be null when parameters are not allowed.
  Eigen::Vector3d vec3(const Model* m = nullptr) const;
  Eigen::Vector3d unitVec3(const Model* m = nullptr) const;  // non-zero, normalised
  double constant(const Model* m) const;                      // number or "$name" at load time

 private:
  const nlohmann::json* j_;
  std::string file_, ptr_;
};

}  // namespace camber
