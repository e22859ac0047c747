#pragma once
// What a study asks for: the objectives and constraints at a design point, with their gradients.
// Studies never call the integrator: they ask an Evaluator, so the optimizer and every study can
// be tested on an analytic problem with a known optimum through the same code path.
//
// x is the normalised design (paper eq. 14): x_j = (b_j - lower_j) / (upper_j - lower_j).
// An evaluation returns the raw objectives psi_i, the constraints g_k (feasible when <= 0) and,
// when asked, their derivatives with respect to x. A design whose simulation fails is part of
// the design space: it comes back with ok = false and the cause, never as an exception.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/project/project.hpp"

namespace camber {

struct DesignEvaluation {
  std::vector<double> x;
  bool ok = false;
  bool has_gradient = false;
  std::string cause;                         // why it failed (time and cause of the failure)
  std::vector<double> psi, f, g;             // raw objectives, normalised objectives, constraints
  std::vector<std::vector<double>> dpsi, df, dg;  // [i][j]: d/dx_j
  double seconds = 0.0;
  long steps = 0;
  long simulations = 0;  // simulations this evaluation ran (0 when it came from the cache)
  bool feasible(double tol = 0.0) const;
  double maxObjective() const;  // max_i f_i (the minimax merit); +inf when failed
};

nlohmann::json toJson(const DesignEvaluation& e, const std::vector<DesignVariable>& vars);
// Inverse of toJson (journal, worker processes): exact for finite doubles.
DesignEvaluation evaluationFromJson(const nlohmann::json& j);

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual const std::vector<DesignVariable>& variables() const = 0;
  size_t dimension() const { return variables().size(); }
  struct Info {
    std::string name, unit, description, maneuver;
  };
  virtual const std::vector<Info>& objectives() const = 0;
  virtual const std::vector<Info>& constraints() const = 0;
  // psi, g and (when `gradient`) dpsi, dg; f/df are left to the caller (normalisation).
  virtual DesignEvaluation evaluate(const std::vector<double>& x, bool gradient) = 0;
};

// The project's vehicle: every maneuver run at the design point (objective + grip + contact per
// maneuver, as the project selects), gradients by direct differentiation (ADOL-C).
class VehicleEvaluator : public Evaluator {
 public:
  VehicleEvaluator(const Project& p, std::vector<DesignVariable> vars);
  const std::vector<DesignVariable>& variables() const override { return vars_; }
  const std::vector<Info>& objectives() const override { return obj_; }
  const std::vector<Info>& constraints() const override { return con_; }
  DesignEvaluation evaluate(const std::vector<double>& x, bool gradient) override;
  // The model at design point x (overrides and design values applied), driven by maneuver i.
  Model modelAt(const std::vector<double>& x, size_t maneuver) const;

 private:
  const Project* p_;
  std::vector<DesignVariable> vars_;
  std::vector<Info> obj_, con_;
};

// Analytic test problems with known optima (docs/optimization.md), through the same studies:
//   "two-circles": psi_0 = |x - a|^2, psi_1 = |x - c|^2 with a = (0.2, 0.7), c = (0.8, 0.3) and the
//   constraint g = x_0 + x_1 - 1.2 <= 0 (inactive at the minimax optimum (0.5, 0.5) under
//   normalisation "none"); designs with x_0 > 0.95 fail ("analytic failure region") so failure
//   handling is exercised.
class AnalyticEvaluator : public Evaluator {
 public:
  explicit AnalyticEvaluator(std::string problem = "two-circles");
  const std::vector<DesignVariable>& variables() const override { return vars_; }
  const std::vector<Info>& objectives() const override { return obj_; }
  const std::vector<Info>& constraints() const override { return con_; }
  DesignEvaluation evaluate(const std::vector<double>& x, bool gradient) override;
  long calls = 0;

 private:
  std::vector<DesignVariable> vars_;
  std::vector<Info> obj_, con_;
};

}  // namespace camber
