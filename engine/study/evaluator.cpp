#include "engine/study/evaluator.hpp"

#include "engine/core/run_control.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"

namespace camber {

bool DesignEvaluation::feasible(double tol) const {
  if (!ok) return false;
  for (double v : g)
    if (!(v <= tol)) return false;
  return true;
}

double DesignEvaluation::maxObjective() const {
  if (!ok || f.empty()) return std::numeric_limits<double>::infinity();
  double m = f[0];
  for (double v : f) m = std::max(m, v);
  return m;
}

namespace {

nlohmann::json orNull(const std::vector<double>& v, bool ok) {
  if (!ok) return nullptr;
  return v;
}

std::vector<std::vector<double>> matrix(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) return {};
  return j.at(key).get<std::vector<std::vector<double>>>();
}

}  // namespace

nlohmann::json toJson(const DesignEvaluation& e, const std::vector<DesignVariable>& vars) {
  std::vector<double> b;
  for (size_t j = 0; j < e.x.size() && j < vars.size(); ++j) b.push_back(vars[j].toB(e.x[j]));
  nlohmann::json out = {{"x", e.x}, {"b", b}, {"status", e.ok ? "ok" : "failed"}};
  if (!e.ok) out["cause"] = e.cause;
  out["psi"] = orNull(e.psi, e.ok);
  out["f"] = orNull(e.f, e.ok);
  out["g"] = orNull(e.g, e.ok);
  out["feasible"] = e.feasible();
  if (e.ok && e.has_gradient) out["gradient"] = {{"psi", e.dpsi}, {"f", e.df}, {"g", e.dg}};
  out["seconds"] = e.seconds;
  out["steps"] = e.steps;
  return out;
}

DesignEvaluation evaluationFromJson(const nlohmann::json& j) {
  DesignEvaluation e;
  e.x = j.at("x").get<std::vector<double>>();
  e.ok = j.at("status") == "ok";
  if (!e.ok) e.cause = j.value("cause", "");
  if (e.ok) {
    e.psi = j.at("psi").get<std::vector<double>>();
    e.f = j.at("f").get<std::vector<double>>();
    e.g = j.at("g").get<std::vector<double>>();
  }
  if (j.contains("gradient")) {
    e.has_gradient = true;
    e.dpsi = matrix(j["gradient"], "psi");
    e.df = matrix(j["gradient"], "f");
    e.dg = matrix(j["gradient"], "g");
  }
  e.seconds = j.value("seconds", 0.0);
  e.steps = j.value("steps", 0L);
  return e;
}

// ---------------------------------------------------------------------------------------------

VehicleEvaluator::VehicleEvaluator(const Project& p, std::vector<DesignVariable> vars) : p_(&p), vars_(std::move(vars)) {
  for (const ProjectManeuver& pm : p.maneuvers) {
    const bool h = pm.objective == "handling", u = pm.objective == "understeer", l = pm.objective == "path_error";
    obj_.push_back({pm.objective, h ? "m/s" : u ? "rad/(m/s^2)" : l ? "m" : "m/s^1.5",
                    h   ? "psi_h = -integral of a_y over the transient interval (paper eq. 10)"
                    : u ? "ISO 4138 understeer gradient (steering-wheel angle / overall ratio - L/R against a_y)"
                    : l ? "ISO 3888-1 path error: r.m.s. lateral deviation of the centre of mass from the reference path"
                        : "psi_c = sqrt(integral of z''^2 dt) over the run (paper eq. 12)",
                    pm.maneuver.name});
    if (p.use_grip)
      con_.push_back({"grip", "-", "KS aggregate of (friction utilisation - " + formatNumber(p.constraint_options.grip_limit) + ")",
                      pm.maneuver.name});
    if (p.use_contact)
      con_.push_back({"contact", "-",
                      "KS aggregate of (" + formatNumber(p.constraint_options.min_load) + " N - Fz) / FNOMIN", pm.maneuver.name});
  }
}

Model VehicleEvaluator::modelAt(const std::vector<double>& x, size_t maneuver) const {
  std::map<std::string, double> sets = p_->overrides;
  for (size_t j = 0; j < vars_.size(); ++j) sets[vars_[j].name] = vars_[j].toB(x[j]);
  return applyManeuver(loadModel(p_->model_file, sets), p_->maneuvers[maneuver].maneuver);
}

DesignEvaluation VehicleEvaluator::evaluate(const std::vector<double>& x, bool gradient) {
  const auto t0 = std::chrono::steady_clock::now();
  DesignEvaluation e;
  e.x = x;
  e.has_gradient = gradient;
  e.ok = true;
  std::vector<int> params;
  for (const DesignVariable& v : vars_) params.push_back(v.param);
  for (size_t i = 0; i < p_->maneuvers.size() && e.ok; ++i) {
    const Maneuver& man = p_->maneuvers[i].maneuver;
    const double nm = static_cast<double>(p_->maneuvers.size());
    ProgressScope scope(man.name, static_cast<double>(i) / nm, static_cast<double>(i + 1) / nm);
    try {
      const Model m = modelAt(x, i);
      const Evaluation ev = evaluateManeuver(m, man, gradient ? params : std::vector<int>{}, p_->constraint_options);
      e.steps += ev.steps;
      ++e.simulations;
      auto dx = [&](const Criterion& c) {
        std::vector<double> d(vars_.size(), 0.0);
        if (gradient)
          for (size_t j = 0; j < vars_.size(); ++j) d[j] = c.gradient[j] * (vars_[j].upper - vars_[j].lower);
        return d;
      };
      e.psi.push_back(ev.objective.value);
      e.dpsi.push_back(dx(ev.objective));
      if (p_->use_grip) {
        e.g.push_back(ev.grip.value);
        e.dg.push_back(dx(ev.grip));
      }
      if (p_->use_contact) {
        e.g.push_back(ev.contact.value);
        e.dg.push_back(dx(ev.contact));
      }
    } catch (const NumericalError& err) {
      e.ok = false;
      e.cause = man.name + ": numerical failure " + err.what();
    } catch (const InputError& err) {
      e.ok = false;
      e.cause = man.name + ": " + err.what();
    }
  }
  if (!gradient) e.dpsi.clear(), e.dg.clear();
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

// ---------------------------------------------------------------------------------------------

AnalyticEvaluator::AnalyticEvaluator(std::string problem) {
  if (problem != "two-circles") throw InputError("", "analytic problem", "unknown analytic problem \"" + problem + "\"");
  for (const char* n : {"x0", "x1"}) {
    DesignVariable v;
    v.name = n;
    v.unit = "-";
    v.lower = 0;
    v.upper = 1;
    v.initial = 0.5;
    vars_.push_back(v);
  }
  vars_[0].initial = 0.1;
  vars_[1].initial = 0.2;
  obj_ = {{"circle_a", "-", "|x - (0.2, 0.7)|^2", "analytic"}, {"circle_c", "-", "|x - (0.8, 0.3)|^2", "analytic"}};
  con_ = {{"sum", "-", "x0 + x1 - 1.2", "analytic"}};
}

DesignEvaluation AnalyticEvaluator::evaluate(const std::vector<double>& x, bool gradient) {
  ++calls;
  DesignEvaluation e;
  e.x = x;
  e.has_gradient = gradient;
  e.simulations = 1;
  if (x[0] > 0.95) {
    e.cause = "analytic failure region (x0 > 0.95)";
    return e;
  }
  e.ok = true;
  const double a[2] = {0.2, 0.7}, c[2] = {0.8, 0.3};
  e.psi = {std::pow(x[0] - a[0], 2) + std::pow(x[1] - a[1], 2), std::pow(x[0] - c[0], 2) + std::pow(x[1] - c[1], 2)};
  e.g = {x[0] + x[1] - 1.2};
  if (gradient) {
    e.dpsi = {{2 * (x[0] - a[0]), 2 * (x[1] - a[1])}, {2 * (x[0] - c[0]), 2 * (x[1] - c[1])}};
    e.dg = {{1.0, 1.0}};
  }
  return e;
}

}  // namespace camber
