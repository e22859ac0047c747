#pragma once
// The study runner: executes a project's studies in order (sensitivity, sweep, optimize, pareto,
// multistart) on an Evaluator, through an Executor, journaling every finished evaluation, and
// returns the results document of docs/results-format.md. No Qt, no printing: progress goes to
// a Progress object that the caller implements (a terminal bar, plain lines, a GUI signal).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/project/project.hpp"
#include "engine/study/evaluator.hpp"
#include "engine/study/executor.hpp"
#include "engine/study/journal.hpp"

namespace camber {

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void begin(const std::string& study, const std::string& what, size_t total) = 0;
  virtual void advance(size_t done, const std::string& note) = 0;
  virtual void end(const std::string& summary) = 0;
};

struct RunContext {
  Executor* executor = nullptr;  // required
  Journal* journal = nullptr;    // optional
  Progress* progress = nullptr;  // optional
};

// Low-discrepancy and grid samples of [0, 1]^n: "sobol" (Boost's Sobol sequence; its first point
// is the centre), "halton" (radical inverses in the first primes, starting at index 1), "grid"
// (per_axis^n points including the bounds).
std::vector<std::vector<double>> sampleDesignSpace(const std::string& kind, size_t n, int points);

// Indices of the points not dominated by another (minimisation of every component).
std::vector<size_t> nondominated(const std::vector<std::vector<double>>& f);

// The design variables of a project once its screening (if any) is done: names and bounds.
std::vector<DesignVariable> designVariables(const Project& p, const Model& base, const std::vector<std::string>& names);

// Runs the whole project on its vehicle (screening first when the design says "from_ranking").
nlohmann::json runProject(const Project& p, const RunContext& ctx);

// Runs the project's studies on a given evaluator (tests use an analytic one). Sensitivity
// studies need the vehicle (`vehicle` non-null).
nlohmann::json runStudies(const Project& p, Evaluator& ev, const RunContext& ctx, VehicleEvaluator* vehicle = nullptr);

}  // namespace camber
