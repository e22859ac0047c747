#pragma once
// Tolerant reading of a results.json document (docs/results-format.md) for the chart builders
// and the report. Every accessor answers "absent" (nullptr, std::nullopt, NaN, an empty vector)
// for a missing member, a null or a value of the wrong type instead of throwing: a failed design
// point has null objectives, an older or partial file lacks whole studies, and a figure must then
// be skipped or drawn without the missing part, never abort the report.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace camber::charts {

using Json = nlohmann::json;

// j[key] when j is an object holding a non-null `key`; nullptr otherwise.
const Json* member(const Json& j, std::string_view key);
// j[key] when it is an array; nullptr otherwise.
const Json* arrayMember(const Json& j, std::string_view key);
// j[key] as a number (finite or not) when it is one.
std::optional<double> number(const Json& j, std::string_view key);
// j[key] as a string when it is one, `fallback` otherwise.
std::string text(const Json& j, std::string_view key, const std::string& fallback = "");
// j[key] as a vector of doubles; elements that are not numbers (null for a failed value) are NaN.
// Empty when j[key] is not an array.
std::vector<double> numbers(const Json& j, std::string_view key);
// Element i of j[key] when it is a number.
std::optional<double> numberAt(const Json& j, std::string_view key, size_t i);
// j[key] as a bool when it is one.
std::optional<bool> boolean(const Json& j, std::string_view key);

// The studies of the given kind ("sweep", "optimize", ...), in file order, with their index in
// results["studies"].
struct StudyRef {
  size_t index = 0;
  const Json* study = nullptr;
};
std::vector<StudyRef> studiesOfKind(const Json& results, std::string_view kind);

// An evaluation (EVAL) is failed when its status says so or it carries no objectives.
bool isFailed(const Json& eval);
// Feasible when "feasible" is true; an evaluation without the flag counts as feasible only when
// every constraint value g is present and <= 0.
bool isFeasible(const Json& eval);

// Name of design variable j ("x<j+1>" when the file does not name it), with its unit.
std::string variableName(const Json& results, size_t j);
std::string variableUnit(const Json& results, size_t j);
size_t variableCount(const Json& results);
// Normalised initial design x0 of variable j: "initial_x", else from "initial", "lower", "upper".
std::optional<double> initialX(const Json& results, size_t j);
// Name of objective i ("f<i+1>" when unnamed).
std::string objectiveName(const Json& results, size_t i);
size_t objectiveCount(const Json& results);

// "m/s^2" -> "m/s²", "m^3" -> "m³", "" -> "-": a unit as printed in axis titles and tables.
std::string prettyUnit(const std::string& unit);
// A file-name-safe stem: lower-case ASCII letters, digits and '-', runs of anything else become
// one '-', at most 60 characters, never empty ("figure").
std::string slug(const std::string& s);
// Compact number for labels and tables (%.4g by default); "—" for NaN.
std::string formatNumber(double v, int digits = 4);

}  // namespace camber::charts
