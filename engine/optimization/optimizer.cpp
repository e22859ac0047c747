#include "engine/optimization/optimizer.hpp"

#include "engine/core/run_control.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <nlopt.hpp>

namespace camber {
namespace {

nlopt::algorithm algorithmOf(const std::string& a) {
  if (a == "SLSQP") return nlopt::LD_SLSQP;
  if (a == "MMA") return nlopt::LD_MMA;
  if (a == "CCSAQ") return nlopt::LD_CCSAQ;
  if (a == "COBYLA") return nlopt::LN_COBYLA;
  if (a == "ISRES") return nlopt::GN_ISRES;
  throw std::invalid_argument("unknown algorithm " + a);
}

const char* resultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    default: return "FAILURE";
  }
}

struct Run {
  size_t n;
  const DesignFunction* f;
  const OptimizerSettings* s;
  OptimizerRun* out;
  std::chrono::steady_clock::time_point t0;
  bool minimax;
  std::vector<double> last_x;
  int best = -1;
  bool best_feasible = false;

  std::vector<double> design(const double* v) const {
    std::vector<double> x(v, v + n);
    for (double& xi : x) xi = std::min(1.0, std::max(0.0, xi));
    return x;
  }
  // Evaluate (through the cache) and record a history step when x is new to this run.
  const DesignEvaluation& at(const double* v, bool grad) {
    const std::vector<double> x = design(v);
    const DesignEvaluation& e = (*f)(x, s->gradient && (grad || s->exact_gradient));
    if (x != last_x) {
      last_x = x;
      OptimizerStep st;
      st.e = e;
      st.evaluation = ++out->evaluations;
      st.merit = meritOf(e, *s);
      const bool feas = feasibleIn(e, *s);
      const bool better = best < 0 || (feas && !best_feasible) ||
                          (feas == best_feasible && st.merit < out->history[static_cast<size_t>(best)].merit);
      if (e.ok && better) {
        if (best >= 0) ++out->iterations;
        best = static_cast<int>(out->history.size());
        best_feasible = feas;
      }
      st.iteration = out->iterations;
      if (e.ok && e.has_gradient && !e.df.empty()) {
        size_t imax = 0;
        for (size_t i = 0; i < e.f.size(); ++i)
          if (e.f[i] > e.f[imax]) imax = i;
        std::vector<double> g(n, 0.0);
        if (s->mode == "weighted") {
          for (size_t i = 0; i < e.f.size(); ++i)
            for (size_t j = 0; j < n; ++j) g[j] += s->weights[i] * e.df[i][j];
        } else {
          const size_t k = s->mode == "epsilon" ? static_cast<size_t>(s->epsilon_objective) : imax;
          g = e.df[k];
        }
        double nn = 0;
        for (double d : g) nn += d * d;
        st.gradient_norm = std::sqrt(nn);
      }
      st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out->history.push_back(std::move(st));
    }
    return e;
  }
};

double objective(unsigned nv, const double* v, double* grad, void* data) {
  Run& r = *static_cast<Run*>(data);
  if (r.minimax) {
    if (grad) {
      for (unsigned j = 0; j < nv; ++j) grad[j] = 0;
      grad[nv - 1] = 1.0;
    }
    return v[nv - 1];
  }
  const DesignEvaluation& e = r.at(v, grad != nullptr);
  const OptimizerSettings& s = *r.s;
  if (!e.ok) {
    if (grad)
      for (unsigned j = 0; j < nv; ++j) grad[j] = 0;
    return kFailedPenalty;
  }
  if (s.mode == "weighted") {
    double val = 0;
    if (grad)
      for (unsigned j = 0; j < nv; ++j) grad[j] = 0;
    for (size_t i = 0; i < e.f.size(); ++i) {
      val += s.weights[i] * e.f[i];
      if (grad)
        for (unsigned j = 0; j < nv; ++j) grad[j] += s.weights[i] * e.df[i][j];
    }
    return val;
  }
  const size_t k = static_cast<size_t>(s.epsilon_objective);
  if (grad)
    for (unsigned j = 0; j < nv; ++j) grad[j] = e.df[k][j];
  return e.f[k];
}

// All inequality constraints at once: minimax f_i - gamma, epsilon f_i - eps_i, then g_k.
void constraints(unsigned m, double* result, unsigned nv, const double* v, double* grad, void* data) {
  Run& r = *static_cast<Run*>(data);
  const OptimizerSettings& s = *r.s;
  const DesignEvaluation& e = r.at(v, grad != nullptr);
  const size_t n = r.n;
  if (grad)
    for (unsigned k = 0; k < m * nv; ++k) grad[k] = 0;
  if (!e.ok) {
    for (unsigned k = 0; k < m; ++k) result[k] = kFailedPenalty;
    return;
  }
  unsigned row = 0;
  for (size_t i = 0; i < e.f.size(); ++i) {
    if (s.mode == "minimax") {
      result[row] = e.f[i] - v[nv - 1];
      if (grad) {
        for (size_t j = 0; j < n; ++j) grad[row * nv + j] = e.df[i][j];
        grad[row * nv + nv - 1] = -1.0;
      }
      ++row;
    } else if (s.mode == "epsilon" && static_cast<int>(i) != s.epsilon_objective) {
      result[row] = e.f[i] - s.epsilon[i];
      if (grad)
        for (size_t j = 0; j < n; ++j) grad[row * nv + j] = e.df[i][j];
      ++row;
    }
  }
  for (size_t k = 0; k < e.g.size(); ++k, ++row) {
    result[row] = e.g[k];
    if (grad)
      for (size_t j = 0; j < n; ++j) grad[row * nv + j] = e.dg[k][j];
  }
}

}  // namespace

double meritOf(const DesignEvaluation& e, const OptimizerSettings& s) {
  if (!e.ok) return std::numeric_limits<double>::infinity();
  if (s.mode == "minimax") return e.maxObjective();
  if (s.mode == "weighted") {
    double v = 0;
    for (size_t i = 0; i < e.f.size(); ++i) v += s.weights[i] * e.f[i];
    return v;
  }
  return e.f[static_cast<size_t>(s.epsilon_objective)];
}

bool feasibleIn(const DesignEvaluation& e, const OptimizerSettings& s, double tol) {
  if (!e.feasible(tol)) return false;
  if (s.mode == "epsilon")
    for (size_t i = 0; i < e.f.size(); ++i)
      if (static_cast<int>(i) != s.epsilon_objective && e.f[i] > s.epsilon[i] + tol) return false;
  return true;
}

OptimizerRun runOptimizer(size_t n, const DesignFunction& f, const OptimizerSettings& s, const std::vector<double>& x0) {
  OptimizerRun out;
  Run r{n, &f, &s, &out, std::chrono::steady_clock::now(), s.mode == "minimax", {}, -1, false};
  const DesignEvaluation& e0 = r.at(x0.data(), s.gradient);
  out.initial = e0;
  if (!e0.ok) {
    out.cause = "the start design failed: " + e0.cause;
    out.result = "START_FAILED";
    out.optimum = e0;
    out.seconds = out.history.back().seconds;
    return out;
  }
  const size_t nv = n + (r.minimax ? 1 : 0);
  // The stochastic methods (ISRES) draw from NLopt's generator, seeded from the clock unless set:
  // a fixed seed makes every run of a project give the same numbers.
  nlopt::srand(1);
  nlopt::opt opt(algorithmOf(s.algorithm), static_cast<unsigned>(nv));
  std::vector<double> lb(nv, 0.0), ub(nv, 1.0);
  std::vector<double> v(x0);
  if (r.minimax) {
    double span = 0;
    for (double fi : e0.f) span = std::max(span, std::abs(fi));
    lb[n] = -10.0 - 10 * span;
    ub[n] = 10.0 + 10 * span;
    v.push_back(e0.maxObjective());
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(objective, &r);
  unsigned m = static_cast<unsigned>(e0.g.size());
  if (r.minimax) m += static_cast<unsigned>(e0.f.size());
  if (s.mode == "epsilon") m += static_cast<unsigned>(e0.f.size() - 1);
  opt.add_inequality_mconstraint(constraints, &r, std::vector<double>(m, kConstraintTolerance));
  std::vector<double> xtol(nv, s.xtol);
  if (r.minimax) xtol[n] = s.ftol;
  opt.set_xtol_abs(xtol);
  opt.set_ftol_abs(s.ftol);
  opt.set_maxeval(s.max_evaluations);
  if (!s.gradient) {
    std::vector<double> step(nv, 0.1);
    if (r.minimax) step[n] = 0.05;
    opt.set_initial_step(step);
  }
  if (s.algorithm == "ISRES") opt.set_population(static_cast<unsigned>(std::max<size_t>(20, 10 * (nv + 1))));
  double fval = 0;
  // The CCSA methods (MMA, CCSAQ) can stop on the f tolerance at an infeasible point when gamma
  // does not move; such a run is restarted from where it stopped, at most 3 times, while
  // evaluations remain.
  for (int restart = 0; restart <= 3; ++restart) {
    try {
      out.result = resultName(opt.optimize(v, fval));
    } catch (const nlopt::roundoff_limited&) {
      out.result = "ROUNDOFF_LIMITED";
    } catch (const nlopt::forced_stop&) {
      out.result = "FORCED_STOP";
    } catch (const std::exception& ex) {
      out.result = std::string("FAILURE: ") + ex.what();
    }
    pollCancel();  // NLopt swallows the callback's Cancelled as a forced stop: let it through
    if (r.best_feasible || out.evaluations >= s.max_evaluations || out.result == "MAXEVAL_REACHED" ||
        out.result == "FORCED_STOP")
      break;
    opt.set_maxeval(std::max(1, s.max_evaluations - out.evaluations));
    if (restart < 3) out.result += " (restarted: infeasible)";
  }
  out.ok = r.best >= 0;
  const OptimizerStep& best = out.history[static_cast<size_t>(std::max(r.best, 0))];
  out.optimum = best.e;
  out.merit = best.merit;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.t0).count();
  return out;
}

nlohmann::json toJson(const OptimizerRun& r, const std::vector<DesignVariable>& vars) {
  nlohmann::json hist = nlohmann::json::array();
  for (const OptimizerStep& s : r.history) {
    nlohmann::json h = toJson(s.e, vars);
    h.erase("gradient");
    h["evaluation"] = s.evaluation;
    h["iteration"] = s.iteration;
    h["gamma"] = std::isfinite(s.merit) ? nlohmann::json(s.merit) : nlohmann::json(nullptr);
    h["gradient_norm"] = s.gradient_norm;
    h["seconds"] = s.seconds;
    hist.push_back(std::move(h));
  }
  nlohmann::json opt = toJson(r.optimum, vars);
  opt["gamma"] = std::isfinite(r.merit) ? nlohmann::json(r.merit) : nlohmann::json(nullptr);
  nlohmann::json out = {{"history", hist},        {"initial", toJson(r.initial, vars)}, {"optimum", opt},
                        {"result", r.result},     {"evaluations", r.evaluations},       {"iterations", r.iterations},
                        {"seconds", r.seconds},   {"ok", r.ok}};
  if (!r.ok) out["cause"] = r.cause;
  return out;
}

}  // namespace camber
