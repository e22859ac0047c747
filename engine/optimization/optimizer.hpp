#pragma once
// Gradient-based and derivative-free optimisation of the normalised objectives through NLopt,
// in the three forms of docs/optimization.md (x in [0, 1]^n, f the normalised objectives, g the
// constraints, feasible when <= 0):
//   minimax  (paper eqs. 15-16): minimise gamma over (x, gamma) s.t. f_i(x) <= gamma, g_k(x) <= 0;
//   weighted: minimise sum_i w_i f_i(x) s.t. g_k(x) <= 0;
//   epsilon:  minimise f_k(x) s.t. f_i(x) <= epsilon_i (i != k), g_k(x) <= 0.
// A design whose evaluation failed is infeasible: its constraints read `kFailedPenalty` with a zero
// gradient, so SLSQP's line search and MMA/CCSAQ's inner iterations step back from it; NLopt never
// sees a NaN. A failed start point ends the run with that cause.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/study/evaluator.hpp"

namespace camber {

inline constexpr double kFailedPenalty = 10.0;   // constraint value of a failed design [-]
inline constexpr double kConstraintTolerance = 1e-6;

struct OptimizerSettings {
  std::string mode = "minimax";     // minimax | weighted | epsilon
  std::string algorithm = "SLSQP";  // SLSQP | MMA | CCSAQ | COBYLA | ISRES
  bool gradient = true;             // the algorithm uses gradients (exact or finite differences)
  // Exact gradients: every point is evaluated with its sensitivities, also where NLopt asks for
  // a value only, so that the objective is one function (the sensitivities change the steps).
  bool exact_gradient = true;
  std::vector<double> weights;      // weighted
  int epsilon_objective = 1;        // epsilon
  std::vector<double> epsilon;
  int max_evaluations = 60;
  double xtol = 1e-3, ftol = 1e-6;
};

struct OptimizerStep {
  DesignEvaluation e;
  int evaluation = 0;   // 1-based count of this run's evaluations
  int iteration = 0;    // improvements of the best point so far (0: the start)
  double merit = 0;     // the form's objective (gamma = max f for minimax)
  double gradient_norm = 0;  // |d merit / dx| (minimax: of the largest f_i)
  double seconds = 0;   // since the start of the run
};

struct OptimizerRun {
  bool ok = false;
  std::string cause;    // when !ok
  std::string result;   // NLopt's result code, e.g. XTOL_REACHED
  std::vector<OptimizerStep> history;
  DesignEvaluation initial, optimum;
  double merit = 0;
  int evaluations = 0, iterations = 0;
  double seconds = 0;
};

// f(x, gradient): the evaluation at x (f, g and, when asked, df and dg normalised).
using DesignFunction = std::function<const DesignEvaluation&(const std::vector<double>& x, bool gradient)>;

OptimizerRun runOptimizer(size_t n, const DesignFunction& f, const OptimizerSettings& s, const std::vector<double>& x0);

// The merit of an evaluation in a form (infinite when failed); and its feasibility (constraints
// and, for epsilon, the epsilon bounds).
double meritOf(const DesignEvaluation& e, const OptimizerSettings& s);
bool feasibleIn(const DesignEvaluation& e, const OptimizerSettings& s, double tol = kConstraintTolerance);

nlohmann::json toJson(const OptimizerRun& r, const std::vector<DesignVariable>& vars);

}  // namespace camber
