#pragma once
// Model files (JSON, documented in docs/model-format.md) to Model, with load-time validation.
#include <map>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "engine/model/model.hpp"

namespace camber {

// Load and validate a model file. `overrides` set named parameters before anything is built
// (command line --set NAME=VALUE); an unknown name is an error. Throws InputError.
Model loadModel(const std::string& path, const std::map<std::string, double>& overrides = {});

// The same from an already parsed document (tests, projects); `file` names it in errors.
Model buildModel(const nlohmann::json& doc, const std::string& file,
                 const std::map<std::string, double>& overrides = {});

// A road description {"mu": ..., "bumps": [{"x_start", "length", "height"}]} (maneuvers use it).
Road parseRoadJson(const nlohmann::json& j, const std::string& file, const std::string& pointer);

}  // namespace camber
