#include "engine/study/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <boost/random/sobol.hpp>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/optimization/optimizer.hpp"
#include "engine/sensitivity/ranking.hpp"
#include "engine/study/problem.hpp"

namespace camber {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ------------------------------------------------------------------------------------------
// Shared state of one run: the problem (cache), finished task products (from the journal) and
// the mapping of tasks onto the executor with journaling.

struct Session {
  const Project* p;
  const RunContext* ctx;
  Problem* problem;
  std::map<std::string, nlohmann::json> products;  // finished tasks by key (journal)
  long failures = 0;

  void journal(const nlohmann::json& rec) const {
    if (ctx->journal) ctx->journal->append(rec);
  }
  void begin(const std::string& study, const std::string& what, size_t total) const {
    if (ctx->progress) ctx->progress->begin(study, what, total);
  }
  void advance(size_t done, const std::string& note = "") const {
    if (ctx->progress) ctx->progress->advance(done, note);
  }
  void end(const std::string& summary) const {
    if (ctx->progress) ctx->progress->end(summary);
  }

  // Runs tasks keyed `key(i)`; a task found in the journal is not run again.
  std::vector<nlohmann::json> map(size_t n, const std::function<std::string(size_t)>& key,
                                   const std::function<nlohmann::json(size_t)>& work) {
    std::vector<nlohmann::json> out(n);
    std::vector<size_t> todo;
    size_t done = 0;
    for (size_t i = 0; i < n; ++i) {
      auto it = products.find(key(i));
      if (it != products.end()) {
        out[i] = it->second;
        ++done;
      } else {
        todo.push_back(i);
      }
    }
    advance(done, done ? "from the journal" : "");
    Problem& pr = *problem;
    const Problem::Sink saved = pr.sink();
    ctx->executor->map(
        todo.size(),
        [&](size_t t, const Executor::Emit& emit) {
          pr.setSink(emit);
          nlohmann::json r = work(todo[t]);
          pr.setSink(saved);
          return r;
        },
        [&](const nlohmann::json& rec) {
          pr.absorb(rec);
          journal(rec);
        },
        [&](size_t t, const nlohmann::json& r) {
          out[todo[t]] = r;
          if (!r.contains("error")) {
            products[key(todo[t])] = r;
            journal({{"product", key(todo[t])}, {"value", r}});
          }
          advance(++done);
        });
    pr.setSink(saved);
    return out;
  }
};

std::string xKey(const std::vector<double>& x) {
  std::string s;
  for (double v : x) {
    if (!s.empty()) s += ',';
    s += nlohmann::json(v).dump();
  }
  return s;
}

// ------------------------------------------------------------------------------------------
// Sensitivity analysis of one maneuver at a model: the paper's Table 2 and time histories.

nlohmann::json sensitivityOf(const Model& m, const Maneuver& man, const std::vector<std::string>& names, int histories,
                             RankOptions ro = {}) {
  const std::vector<int> params = selectParameters(m, names);
  const SimulationOptions so = maneuverOptions(man);
  const SensitivityResult r = simulateWithSensitivities(m, so, params);
  ro.noise_floor = 100.0 * so.integrator.atol;
  const std::vector<RankEntry> rank = rankParameters(m, r, ro);
  const bool change = ro.measure == RankMeasure::Change;
  nlohmann::json ranking = nlohmann::json::array(), hist = nlohmann::json::array();
  for (const RankEntry& e : rank)
    ranking.push_back({{"name", e.name}, {"unit", e.unit}, {"normalised", e.normalised}, {"raw", e.raw},
                       {"coordinate", e.coordinate}, {"channel_unit", e.channel_unit}, {"time", e.time},
                       {"relative", std::isfinite(e.relative) ? nlohmann::json(e.relative) : nlohmann::json()}});
  const auto& t = r.simulation.find("t")->values;
  const size_t every = std::max<size_t>(1, t.size() / 1000);
  for (size_t k = 0; k < rank.size() && static_cast<int>(k) < histories; ++k) {
    const RankEntry& e = rank[k];
    if (e.coordinate.empty()) continue;
    size_t j = 0;
    while (j < r.params.size() && r.params[j] != e.param) ++j;
    const std::vector<double>* s = r.find(j, e.coordinate);
    if (!s) continue;
    const Parameter& p = m.parameters[static_cast<size_t>(e.param)];
    std::vector<double> tt, vv;
    for (size_t i = 0; i < t.size(); i += every) {
      tt.push_back(t[i]);
      vv.push_back(((*s)[i] - (change ? s->front() : 0.0)) * (p.upper - p.lower));
    }
    hist.push_back({{"parameter", e.name}, {"channel", e.coordinate}, {"unit", e.channel_unit + " per unit of normalised " + e.name},
                    {"measure", change ? "change from t = 0" : "raw"},
                    {"t", tt}, {"values", vv}});
  }
  return {{"maneuver", man.name}, {"ranking", ranking}, {"histories", hist}, {"steps", r.simulation.stats.steps},
          {"seconds", r.simulation.wall_seconds}};
}

Model baseModel(const Project& p, size_t i) {
  return applyManeuver(loadModel(p.model_file, p.overrides), p.maneuvers[i].maneuver);
}

// ------------------------------------------------------------------------------------------

OptimizerSettings settingsOf(const StudySpec& s) {
  OptimizerSettings o;
  o.mode = s.mode;
  o.algorithm = s.algorithm;
  o.gradient = s.gradients != "none";
  o.exact_gradient = s.gradients == "exact";
  o.weights = s.weights;
  o.epsilon_objective = s.epsilon_objective;
  o.epsilon = s.epsilon;
  o.max_evaluations = s.max_evaluations;
  o.xtol = s.xtol;
  o.ftol = s.ftol;
  return o;
}

// The design function of a study: exact gradients from the evaluator, or forward differences of
// value-only evaluations (step h in x, backwards at the upper bound), or values only.
class DesignFunctionOf {
 public:
  DesignFunctionOf(Problem& pr, const StudySpec& s) : pr_(pr), s_(s) {}
  const DesignEvaluation& operator()(const std::vector<double>& x, bool gradient) {
    if (s_.gradients == "exact") return pr_.at(x, true);
    if (!gradient || s_.gradients == "none") return pr_.at(x, false);
    const std::string k = xKey(x);
    if (auto it = fd_.find(k); it != fd_.end()) return it->second;
    DesignEvaluation e = pr_.at(x, false);
    if (e.ok) {
      const size_t n = x.size();
      e.df.assign(e.f.size(), std::vector<double>(n, 0.0));
      e.dg.assign(e.g.size(), std::vector<double>(n, 0.0));
      for (size_t j = 0; j < n && e.ok; ++j) {
        std::vector<double> xj = x;
        const double h = x[j] + s_.fd_step <= 1.0 ? s_.fd_step : -s_.fd_step;
        xj[j] += h;
        const DesignEvaluation& ej = pr_.at(xj, false);
        if (!ej.ok) {
          e.ok = false;
          e.cause = "finite-difference point failed: " + ej.cause;
          break;
        }
        for (size_t i = 0; i < e.f.size(); ++i) e.df[i][j] = (ej.f[i] - e.f[i]) / h;
        for (size_t i = 0; i < e.g.size(); ++i) e.dg[i][j] = (ej.g[i] - e.g[i]) / h;
      }
      e.has_gradient = e.ok;
    }
    return fd_.emplace(k, std::move(e)).first->second;
  }

 private:
  Problem& pr_;
  const StudySpec& s_;
  std::map<std::string, DesignEvaluation> fd_;
};

nlohmann::json studyHeader(const StudySpec& s, const char* kind) { return {{"name", s.name}, {"kind", kind}}; }

std::vector<double> startOf(const StudySpec& s, const std::vector<DesignVariable>& vars) {
  if (s.start) return *s.start;
  std::vector<double> x;
  for (const DesignVariable& v : vars) x.push_back(v.toX(v.initial));
  return x;
}

OptimizerRun optimizeWithProgress(Session& ss, const StudySpec& spec, const OptimizerSettings& o,
                                  const std::vector<double>& x0, size_t* counter = nullptr) {
  DesignFunctionOf fn(*ss.problem, spec);
  size_t local = 0;
  size_t& count = counter ? *counter : local;
  const DesignFunction f = [&](const std::vector<double>& x, bool g) -> const DesignEvaluation& {
    const DesignEvaluation& e = fn(x, g);
    ss.advance(++count, e.ok ? "" : "failed design: " + e.cause);
    return e;
  };
  return runOptimizer(x0.size(), f, o, x0);
}

// ------------------------------------------------------------------------------------------

nlohmann::json runSensitivity(Session& ss, const StudySpec& s, VehicleEvaluator* vehicle) {
  if (!vehicle) throw InputError(ss.p->file, s.pointer, "a sensitivity study needs a vehicle model");
  const auto t0 = Clock::now();
  const size_t nm = ss.p->maneuvers.size();
  std::vector<std::string> names = s.parameters;
  if (names.empty()) names = {"design"};
  ss.begin(s.name, "maneuvers", nm);
  std::string joined;
  for (const std::string& n : names) joined += n + ",";
  RankOptions ro;
  ro.channels = s.rank_by;
  ro.measure = s.measure == "change" ? RankMeasure::Change : RankMeasure::Raw;
  ro.source_file = ss.p->file;
  ro.source_where = s.pointer + "/rank_by";
  joined += ";rank_by=";
  for (const std::string& c : s.rank_by) joined += c + ",";
  joined += ";measure=" + s.measure;
  const auto r = ss.map(
      nm, [&](size_t i) { return "sensitivity:" + s.name + ":" + std::to_string(i) + ":" + joined; },
      [&](size_t i) { return sensitivityOf(baseModel(*ss.p, i), ss.p->maneuvers[i].maneuver, names, s.histories, ro); });
  nlohmann::json out = studyHeader(s, "sensitivity");
  out["maneuvers"] = r;
  out["seconds"] = since(t0);
  ss.end("ranked " + std::to_string(r.empty() ? 0 : r[0].value("ranking", nlohmann::json::array()).size()) +
         " parameters on " + std::to_string(nm) + " maneuvers");
  return out;
}

nlohmann::json runSweep(Session& ss, const StudySpec& s) {
  const auto t0 = Clock::now();
  const std::vector<std::vector<double>> pts = sampleDesignSpace(s.sample, ss.problem->dimension(), s.points);
  ss.begin(s.name, "design points", pts.size());
  Problem& pr = *ss.problem;
  const auto vars = pr.variables();
  const auto res = ss.map(
      pts.size(), [&](size_t i) { return "point:" + xKey(pts[i]); },
      [&](size_t i) { return pr.record(pr.at(pts[i], false)); });
  nlohmann::json points = nlohmann::json::array();
  std::vector<std::vector<double>> feas_f;
  std::vector<size_t> feas_idx;
  long ok = 0, failed = 0, feasible = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    DesignEvaluation e;
    if (res[i].contains("error")) {
      e.x = pts[i];
      e.cause = res[i]["error"].get<std::string>();
    } else {
      pr.absorb(res[i]);
      e = pr.at(pts[i], false);  // from the cache: normalised
    }
    if (e.ok) ++ok; else ++failed;
    if (e.feasible()) {
      ++feasible;
      feas_f.push_back(e.f);
      feas_idx.push_back(i);
    }
    points.push_back(toJson(e, vars));
  }
  std::vector<size_t> nd;
  for (size_t k : nondominated(feas_f)) nd.push_back(feas_idx[k]);
  ss.failures += failed;
  nlohmann::json out = studyHeader(s, "sweep");
  out["sample"] = s.sample;
  out["points"] = points;
  out["nondominated"] = nd;
  out["counts"] = {{"total", pts.size()}, {"ok", ok}, {"failed", failed}, {"feasible", feasible}};
  out["seconds"] = since(t0);
  ss.end(std::to_string(pts.size()) + " points: " + std::to_string(feasible) + " feasible, " +
         std::to_string(ok - feasible) + " infeasible, " + std::to_string(failed) + " failed; " +
         std::to_string(nd.size()) + " non-dominated");
  return out;
}

nlohmann::json runOptimize(Session& ss, const StudySpec& s, nlohmann::json* best) {
  const auto t0 = Clock::now();
  const long sims0 = ss.problem->simulations();
  const auto vars = ss.problem->variables();
  ss.begin(s.name, "evaluations", static_cast<size_t>(s.max_evaluations));
  const OptimizerRun r = optimizeWithProgress(ss, s, settingsOf(s), startOf(s, vars));
  nlohmann::json out = studyHeader(s, "optimize");
  out.update(toJson(r, vars));
  out["mode"] = s.mode;
  out["algorithm"] = s.algorithm;
  out["gradients"] = s.gradients;
  out["simulations"] = ss.problem->simulations() - sims0;
  out["seconds"] = since(t0);
  for (const OptimizerStep& st : r.history)
    if (!st.e.ok) ++ss.failures;
  if (best && r.ok) *best = out["optimum"];
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s after %d evaluations, %d iterations: merit %.6g (start %.6g)", r.result.c_str(),
                r.evaluations, r.iterations, r.merit, r.history.empty() ? 0.0 : r.history.front().merit);
  ss.end(r.ok ? buf : r.cause);
  return out;
}

nlohmann::json runPareto(Session& ss, const StudySpec& s, VehicleEvaluator* vehicle, const nlohmann::json& best_known) {
  const auto t0 = Clock::now();
  const auto vars = ss.problem->variables();
  const size_t np = static_cast<size_t>(s.points);
  ss.begin(s.name, "evaluations", static_cast<size_t>(s.max_evaluations) * np);
  size_t count = 0;
  OptimizerSettings anchor = settingsOf(s);
  anchor.mode = "weighted";
  // The ends of the front start from the best design an earlier study found (a min-max optimum
  // lies on the front), else from the study's start.
  std::vector<double> x0 = best_known.is_object() && best_known.contains("x") ? best_known["x"].get<std::vector<double>>()
                                                                               : startOf(s, vars);
  // The two ends of the front: each objective minimised alone.
  anchor.weights = {1.0, 0.0};
  const OptimizerRun a0 = optimizeWithProgress(ss, s, anchor, x0, &count);
  anchor.weights = {0.0, 1.0};
  const OptimizerRun a1 = optimizeWithProgress(ss, s, anchor, x0, &count);
  nlohmann::json points = nlohmann::json::array();
  nlohmann::json out = studyHeader(s, "pareto");
  out["method"] = "epsilon-constraint";
  if (!a0.ok || !a1.ok || !a0.optimum.ok || !a1.optimum.ok) {
    out["points"] = points;
    out["error"] = "an end of the front could not be found: " + (a0.ok ? a1.cause : a0.cause);
    ss.end(out["error"]);
    return out;
  }
  const double hi = a1.optimum.f[0], lo = a0.optimum.f[0];
  // Along the front from the comfort end (f1 smallest) towards the handling end, each point
  // warm-started from its neighbour: minimise f1 s.t. f0 <= eps.
  std::vector<nlohmann::json> chain;
  auto push = [&](const DesignEvaluation& e, double eps, const std::string& how, int evals) {
    nlohmann::json j = toJson(e, vars);
    j["epsilon"] = eps;
    j["solved_by"] = how;
    j["evaluations"] = evals;
    chain.push_back(j);
  };
  push(a1.optimum, hi, "minimise f1 alone", a1.evaluations);
  std::vector<double> warm = a1.optimum.x;
  for (size_t k = 1; k + 1 < np; ++k) {
    const double eps = hi - (hi - lo) * static_cast<double>(k) / static_cast<double>(np - 1);
    OptimizerSettings o = settingsOf(s);
    o.mode = "epsilon";
    o.epsilon_objective = 1;
    o.epsilon = {eps, 0.0};
    const OptimizerRun r = optimizeWithProgress(ss, s, o, warm, &count);
    if (r.ok && feasibleIn(r.optimum, o, 1e-4)) {
      push(r.optimum, eps, "minimise f1 s.t. f0 <= epsilon", r.evaluations);
      warm = r.optimum.x;
    } else {
      nlohmann::json j = toJson(r.optimum, vars);
      j["epsilon"] = eps;
      j["status"] = "failed";
      j["cause"] = r.ok ? "no feasible point found for this epsilon (" + r.result + ")" : r.cause;
      chain.push_back(j);
      ++ss.failures;
    }
  }
  push(a0.optimum, lo, "minimise f0 alone", a0.evaluations);
  std::reverse(chain.begin(), chain.end());  // ordered by f0 ascending
  // A point another one dominates did not converge (its run stopped early, e.g. on the evaluation
  // limit): it stays in the list, marked, and is not drawn as part of the front.
  for (size_t i = 0; i < chain.size(); ++i) {
    if (chain[i].value("status", "") != "ok") continue;
    for (size_t k = 0; k < chain.size(); ++k) {
      if (k == i || chain[k].value("status", "") != "ok") continue;
      const auto &fi = chain[i]["f"], &fk = chain[k]["f"];
      if (fk[0].get<double>() <= fi[0].get<double>() - 1e-6 && fk[1].get<double>() <= fi[1].get<double>() - 1e-6) {
        chain[i]["status"] = "dominated";
        chain[i]["cause"] = "dominated by front point " + std::to_string(k) + ": its run did not converge (" +
                            chain[i].value("solved_by", "") + ")";
        break;
      }
    }
  }
  // State sensitivities and parameter ranking at every Pareto point (all design parameters).
  if (s.ranking && vehicle) {
    const size_t nm = ss.p->maneuvers.size();
    ss.begin(s.name + "-ranking", "sensitivity runs", chain.size() * nm);
    const auto rk = ss.map(
        chain.size() * nm, [&](size_t t) { return "pareto-ranking:" + xKey(chain[t / nm]["x"]) + ":" + std::to_string(t % nm); },
        [&](size_t t) {
          const std::vector<double> x = chain[t / nm]["x"];
          return sensitivityOf(vehicle->modelAt(x, t % nm), ss.p->maneuvers[t % nm].maneuver, {"design"}, 0);
        });
    for (size_t t = 0; t < rk.size(); ++t) {
      nlohmann::json entry = {{"maneuver", ss.p->maneuvers[t % nm].maneuver.name}};
      if (rk[t].contains("error")) {
        entry["error"] = rk[t]["error"];
      } else {
        nlohmann::json e = nlohmann::json::array();
        for (const auto& r : rk[t]["ranking"])
          e.push_back({{"name", r["name"]}, {"normalised", r["normalised"]}, {"coordinate", r["coordinate"]}, {"time", r["time"]}});
        entry["entries"] = e;
      }
      chain[t / nm]["ranking"].push_back(entry);
    }
    ss.end("ranked the design parameters at " + std::to_string(chain.size()) + " Pareto points");
  }
  for (auto& c : chain) points.push_back(c);
  out["points"] = points;
  out["seconds"] = since(t0);
  ss.end(std::to_string(points.size()) + " points on the front, f0 from " + formatNumber(lo) + " to " + formatNumber(hi));
  return out;
}

nlohmann::json runMultistart(Session& ss, const StudySpec& s, const nlohmann::json& results) {
  const auto t0 = Clock::now();
  const auto vars = ss.problem->variables();
  const size_t n = vars.size();
  // Starts spread over the box: the Sobol sequence after its centre point.
  std::vector<std::vector<double>> starts = sampleDesignSpace("sobol", n, s.starts + 1);
  starts.erase(starts.begin());
  const size_t ntasks = starts.size() + (s.global.empty() ? 0 : 1);
  ss.begin(s.name, "optimisations", ntasks);
  Problem& pr = *ss.problem;
  const auto res = ss.map(
      ntasks, [&](size_t i) { return "multistart:" + s.name + ":" + (i < starts.size() ? xKey(starts[i]) : "global"); },
      [&](size_t i) {
        OptimizerSettings o = settingsOf(s);
        StudySpec local = s;
        std::vector<double> x0;
        if (i < starts.size()) {
          x0 = starts[i];
        } else {
          o.algorithm = s.global;
          o.gradient = false;
          o.exact_gradient = false;
          o.max_evaluations = s.global_evaluations;
          local.gradients = "none";
          for (const DesignVariable& v : vars) x0.push_back(v.toX(v.initial));
        }
        DesignFunctionOf fn(pr, local);
        const OptimizerRun r = runOptimizer(n, [&](const std::vector<double>& x, bool g) -> const DesignEvaluation& { return fn(x, g); }, o, x0);
        nlohmann::json end = toJson(r.optimum, vars);
        end["gamma"] = std::isfinite(r.merit) ? nlohmann::json(r.merit) : nlohmann::json(nullptr);
        end.erase("gradient");
        nlohmann::json start = toJson(r.initial, vars);
        start.erase("gradient");
        return nlohmann::json{{"start", start}, {"end", end}, {"evaluations", r.evaluations}, {"iterations", r.iterations},
                              {"result", r.result}, {"algorithm", o.algorithm}, {"ok", r.ok}, {"seconds", r.seconds}};
      });
  // Clusters of the converged optima (feasible ends), by distance in x.
  nlohmann::json runs = nlohmann::json::array(), clusters = nlohmann::json::array();
  std::vector<std::vector<double>> centres;
  int best = -1;
  double best_gamma = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < res.size(); ++i) {
    nlohmann::json r = res[i];
    if (i >= starts.size()) r["global"] = true;
    if (r.contains("error") || !r.value("ok", false) || !r["end"].value("feasible", false)) {
      r["cluster"] = nullptr;
      if (r.contains("error")) ++ss.failures;
      runs.push_back(r);
      continue;
    }
    const std::vector<double> x = r["end"]["x"];
    size_t c = 0;
    for (; c < centres.size(); ++c) {
      double d = 0;
      for (size_t j = 0; j < n; ++j) d = std::max(d, std::abs(x[j] - centres[c][j]));
      if (d <= s.cluster_tolerance) break;
    }
    if (c == centres.size()) {
      centres.push_back(x);
      clusters.push_back({{"x", x}, {"f", r["end"]["f"]}, {"gamma", r["end"]["gamma"]}, {"runs", nlohmann::json::array()}});
    }
    clusters[c]["runs"].push_back(i);
    r["cluster"] = c;
    const double g = r["end"]["gamma"].is_number() ? r["end"]["gamma"].get<double>() : std::numeric_limits<double>::infinity();
    if (g < clusters[c]["gamma"].get<double>()) {
      clusters[c]["gamma"] = g;
      clusters[c]["x"] = x;
      clusters[c]["f"] = r["end"]["f"];
    }
    if (g < best_gamma) {
      best_gamma = g;
      best = static_cast<int>(i);
    }
    runs.push_back(r);
  }
  nlohmann::json out = studyHeader(s, "multistart");
  out["runs"] = runs;
  out["clusters"] = clusters;
  out["best"] = best >= 0 ? nlohmann::json(best) : nlohmann::json(nullptr);
  // Does the best optimum match the best feasible sweep sample (min-max merit)?
  out["agrees_with_sweep"] = nullptr;
  for (const auto& st : results) {
    if (st.value("kind", "") != "sweep") continue;
    double sweep_best = std::numeric_limits<double>::infinity();
    for (const auto& pt : st["points"])
      if (pt.value("feasible", false)) {
        double m = -std::numeric_limits<double>::infinity();
        for (double f : pt["f"]) m = std::max(m, f);
        sweep_best = std::min(sweep_best, m);
      }
    out["sweep_best_gamma"] = std::isfinite(sweep_best) ? nlohmann::json(sweep_best) : nlohmann::json(nullptr);
    out["agrees_with_sweep"] = best >= 0 && std::isfinite(sweep_best) && best_gamma <= sweep_best + 1e-3;
  }
  out["seconds"] = since(t0);
  ss.end(std::to_string(res.size()) + " runs, " + std::to_string(clusters.size()) + " distinct optima" +
         (best >= 0 ? ", best gamma " + formatNumber(best_gamma) : ""));
  return out;
}

// Time histories of the objective channels at the initial design and at an optimum (Fig. 9).
nlohmann::json objectiveRuns(Session& ss, VehicleEvaluator& ve, const std::string& study, const std::vector<double>& x0,
                             const std::vector<double>& xo) {
  const size_t nm = ss.p->maneuvers.size();
  ss.begin(study + "-runs", "simulations", 2 * nm);
  const auto res = ss.map(
      2 * nm, [&](size_t t) { return "run:" + xKey(t < nm ? x0 : xo) + ":" + std::to_string(t % nm); },
      [&](size_t t) {
        const size_t i = t % nm;
        const ProjectManeuver& pm = ss.p->maneuvers[i];
        const SimulationResult r = simulate(ve.modelAt(t < nm ? x0 : xo, i), maneuverOptions(pm.maneuver));
        const std::string ch = pm.objective == "handling"     ? "vehicle.ay"
                               : pm.objective == "understeer" ? "vehicle.cg.ay"
                               : pm.objective == "path_error" ? "vehicle.cg.y"
                                                              : "vehicle.az";
        return nlohmann::json{{"maneuver", pm.maneuver.name}, {"objective", pm.objective}, {"design", t < nm ? "initial" : "optimum"},
                              {"study", study}, {"channel", ch}, {"unit", r.find(ch)->unit},
                              {"t", r.find("t")->values}, {"values", r.find(ch)->values}};
      });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : res)
    if (!r.contains("error")) out.push_back(r);
  ss.end("initial and optimum simulated");
  return out;
}

nlohmann::json header(const Project& p, const Problem& pr, const DesignEvaluation& initial) {
  nlohmann::json vars = nlohmann::json::array(), objs = nlohmann::json::array(), cons = nlohmann::json::array();
  for (const DesignVariable& v : pr.variables())
    vars.push_back({{"name", v.name}, {"unit", v.unit}, {"description", v.description}, {"lower", v.lower}, {"upper", v.upper},
                    {"initial", v.initial}, {"initial_x", v.toX(v.initial)}});
  const auto& oi = pr.evaluator().objectives();
  for (size_t i = 0; i < oi.size(); ++i)
    objs.push_back({{"name", oi[i].name}, {"maneuver", oi[i].maneuver}, {"unit", oi[i].unit}, {"description", oi[i].description},
                    {"initial", initial.psi[i]}, {"offset", pr.offset()[i]}, {"scale", pr.scale()[i]}});
  for (const auto& c : pr.evaluator().constraints())
    cons.push_back({{"name", c.name}, {"maneuver", c.maneuver}, {"unit", c.unit}, {"description", c.description}});
  return {{"format", "camber-results/1"},
          {"camber_version", "0.1.0"},
          {"project", {{"file", p.file}, {"name", p.name}, {"description", p.description}, {"hash", p.hash}}},
          {"design_variables", vars},
          {"objectives", objs},
          {"constraints", cons},
          {"normalisation", p.normalisation == Normalisation::Initial ? "initial" : "none"},
          {"initial", toJson(initial, pr.variables())}};
}

void loadJournal(Session& ss) {
  if (!ss.ctx->journal) return;
  for (const auto& rec : ss.ctx->journal->loaded()) {
    if (rec.contains("evaluation")) ss.problem->absorb(rec);
    else if (rec.contains("product")) ss.products[rec["product"].get<std::string>()] = rec["value"];
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------

std::vector<std::vector<double>> sampleDesignSpace(const std::string& kind, size_t n, int points) {
  std::vector<std::vector<double>> out;
  if (kind == "grid") {
    const size_t k = static_cast<size_t>(points);
    size_t total = 1;
    for (size_t j = 0; j < n; ++j) total *= k;
    for (size_t idx = 0; idx < total; ++idx) {
      std::vector<double> x(n);
      size_t r = idx;
      for (size_t j = 0; j < n; ++j, r /= k) x[j] = k == 1 ? 0.5 : static_cast<double>(r % k) / static_cast<double>(k - 1);
      out.push_back(x);
    }
  } else if (kind == "halton") {
    static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71};
    if (n > 20) throw InputError("", "sweep", "a Halton sample takes at most 20 design parameters (use sobol)");
    for (int i = 1; i <= points; ++i) {
      std::vector<double> x(n);
      for (size_t j = 0; j < n; ++j) {
        double f = 1, r = 0;
        for (int v = i; v > 0; v /= primes[j]) {
          f /= primes[j];
          r += f * (v % primes[j]);
        }
        x[j] = r;
      }
      out.push_back(x);
    }
  } else {
    boost::random::sobol s(static_cast<unsigned>(n));
    const double scale = static_cast<double>(s.max()) + 1.0;
    for (int i = 0; i < points; ++i) {
      std::vector<double> x(n);
      for (size_t j = 0; j < n; ++j) x[j] = static_cast<double>(s()) / scale;
      out.push_back(x);
    }
  }
  return out;
}

std::vector<size_t> nondominated(const std::vector<std::vector<double>>& f) {
  std::vector<size_t> out;
  for (size_t i = 0; i < f.size(); ++i) {
    bool dominated = false;
    for (size_t k = 0; k < f.size() && !dominated; ++k) {
      if (k == i) continue;
      bool all_le = true, one_lt = false;
      for (size_t c = 0; c < f[i].size(); ++c) {
        all_le = all_le && f[k][c] <= f[i][c];
        one_lt = one_lt || f[k][c] < f[i][c];
      }
      dominated = all_le && one_lt;
    }
    if (!dominated) out.push_back(i);
  }
  return out;
}

std::vector<DesignVariable> designVariables(const Project& p, const Model& base, const std::vector<std::string>& names) {
  std::vector<DesignVariable> out;
  for (const std::string& n : names) {
    const int pi = base.findParameter(n);
    if (pi < 0) throw InputError(p.file, "/design/parameters", "unknown parameter \"" + n + "\"");
    const Parameter& q = base.parameters[static_cast<size_t>(pi)];
    DesignVariable v;
    v.name = n;
    v.unit = q.unit;
    v.description = q.description;
    v.param = pi;
    v.initial = q.value;
    if (auto it = p.design.bounds.find(n); it != p.design.bounds.end()) {
      v.lower = it->second.first;
      v.upper = it->second.second;
    } else if (q.bounds_declared) {
      // The model's own window (a hardpoint's ±20 mm: factors of a coordinate mean nothing).
      v.lower = q.lower;
      v.upper = q.upper;
    } else {
      const double a = p.design.default_lower * q.value, b = p.design.default_upper * q.value;
      v.lower = std::min(a, b);
      v.upper = std::max(a, b);
    }
    if (!(v.upper > v.lower))
      throw InputError(p.file, "/design/bounds/" + n, "the bounds of \"" + n + "\" are empty (its value is " + formatNumber(q.value) +
                                                           "): give explicit bounds");
    if (v.initial < v.lower || v.initial > v.upper)
      throw InputError(p.file, "/design/bounds/" + n, "the initial value " + formatNumber(v.initial) + " " + v.unit +
                                                          " lies outside the bounds");
    out.push_back(v);
  }
  return out;
}

nlohmann::json runStudies(const Project& p, Evaluator& ev, const RunContext& ctx, VehicleEvaluator* vehicle) {
  const auto t0 = Clock::now();
  Problem pr(ev, p.normalisation);
  Session ss{&p, &ctx, &pr, {}, 0};
  pr.setSink([&](const nlohmann::json& rec) { ss.journal(rec); });
  loadJournal(ss);
  // The initial design fixes the normalisation.
  std::vector<double> x0;
  for (const DesignVariable& v : ev.variables()) x0.push_back(v.toX(v.initial));
  const DesignEvaluation& init = pr.at(x0, false);
  if (!init.ok) throw NumericalError(0.0, "the initial design failed: " + init.cause);
  pr.setReference(init);
  nlohmann::json results = header(p, pr, pr.at(x0, false));
  nlohmann::json studies = nlohmann::json::array(), runs = nlohmann::json::array(), best_optimum;
  for (const StudySpec& s : p.studies) {
    nlohmann::json optimum;
    switch (s.kind) {
      case StudySpec::Kind::Sensitivity: studies.push_back(runSensitivity(ss, s, vehicle)); break;
      case StudySpec::Kind::Sweep: studies.push_back(runSweep(ss, s)); break;
      case StudySpec::Kind::Optimize:
        studies.push_back(runOptimize(ss, s, &optimum));
        if (!optimum.is_null() && optimum.value("feasible", false)) best_optimum = optimum;
        if (vehicle && !optimum.is_null())
          for (auto& r : objectiveRuns(ss, *vehicle, s.name, x0, optimum["x"])) runs.push_back(r);
        break;
      case StudySpec::Kind::Pareto: studies.push_back(runPareto(ss, s, vehicle, best_optimum)); break;
      case StudySpec::Kind::Multistart: studies.push_back(runMultistart(ss, s, studies)); break;
    }
  }
  results["studies"] = studies;
  results["runs"] = runs;
  results["failures"] = ss.failures;
  results["evaluations_computed"] = pr.computed();
  results["seconds"] = since(t0);
  return results;
}

nlohmann::json runProject(const Project& p, const RunContext& ctx) {
  std::vector<std::string> names = p.design.names;
  nlohmann::json screening;
  if (p.design.from_ranking > 0) {
    // Screening: every design parameter of the model ranked on every maneuver; a parameter's
    // score is its best normalised sensitivity relative to the top one of that maneuver.
    StudySpec s;
    s.kind = StudySpec::Kind::Sensitivity;
    s.name = "screening";
    s.parameters = {"design"};
    AnalyticEvaluator dummy;  // the session needs a problem; the screening evaluates no design
    Problem pr(dummy, Normalisation::None);
    Session ss{&p, &ctx, &pr, {}, 0};
    loadJournal(ss);
    ss.begin("screening", "maneuvers", p.maneuvers.size());
    const auto r = ss.map(
        p.maneuvers.size(), [&](size_t i) { return "screening:" + std::to_string(i); },
        [&](size_t i) { return sensitivityOf(baseModel(p, i), p.maneuvers[i].maneuver, {"design"}, s.histories); });
    std::map<std::string, double> score;
    for (const auto& m : r) {
      if (m.contains("error")) throw NumericalError(0.0, "the screening sensitivity run failed: " + m["error"].get<std::string>());
      const double top = m["ranking"].empty() ? 1.0 : std::max(1e-300, m["ranking"][0]["normalised"].get<double>());
      for (const auto& e : m["ranking"]) {
        double& sc = score[e["name"]];
        sc = std::max(sc, e["normalised"].get<double>() / top);
      }
    }
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [n, v] : score) order.push_back({-v, n});
    std::sort(order.begin(), order.end());
    for (size_t k = 0; k < order.size() && static_cast<int>(k) < p.design.from_ranking; ++k) names.push_back(order[k].second);
    nlohmann::json scores = nlohmann::json::array();
    for (const auto& [v, n] : order) scores.push_back({{"name", n}, {"score", -v}});
    screening = {{"name", "screening"}, {"kind", "sensitivity"}, {"maneuvers", r}, {"scores", scores}, {"chosen", names}};
    ss.end("chose " + std::to_string(names.size()) + " design parameters");
  }
  const Model base = loadModel(p.model_file, p.overrides);
  VehicleEvaluator ve(p, designVariables(p, base, names));
  nlohmann::json results = runStudies(p, ve, ctx, &ve);
  if (!screening.is_null()) results["studies"].insert(results["studies"].begin(), screening);
  return results;
}

}  // namespace camber
