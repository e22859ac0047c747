// Studies, optimizer, executors and journal on the analytic problem with a known optimum and a
// known front (engine/study/evaluator.hpp: two circles), through the same code path as the
// vehicle: runStudies -> Problem (cache, normalisation) -> NLopt / executors / journal.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/core/errors.hpp"
#include "engine/optimization/optimizer.hpp"
#include "engine/study/problem.hpp"
#include "engine/study/runner.hpp"

namespace camber {
namespace {

Project analyticProject(std::vector<StudySpec> studies) {
  Project p;
  p.file = "analytic.json";
  p.name = "two circles";
  p.hash = "test";
  p.normalisation = Normalisation::None;
  p.studies = std::move(studies);
  return p;
}

StudySpec study(StudySpec::Kind k, const std::string& name) {
  StudySpec s;
  s.kind = k;
  s.name = name;
  return s;
}

// Distance from x to the segment a-c (the exact Pareto set of the two circles).
double distanceToFront(const std::vector<double>& x) {
  const double a[2] = {0.2, 0.7}, c[2] = {0.8, 0.3};
  const double d[2] = {c[0] - a[0], c[1] - a[1]};
  double t = ((x[0] - a[0]) * d[0] + (x[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]);
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(x[0] - a[0] - t * d[0], x[1] - a[1] - t * d[1]);
}

void stripTimes(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* k : {"seconds", "wall_seconds"}) j.erase(k);
    for (auto& [k, v] : j.items()) stripTimes(v);
  } else if (j.is_array()) {
    for (auto& v : j) stripTimes(v);
  }
}

TEST(Optimizer, MinimaxFindsTheKnownOptimumWithEveryGradientMethod) {
  // Minimax of |x-a|^2 and |x-c|^2: the midpoint (0.5, 0.5), gamma = 0.13, from several starts.
  for (const char* alg : {"SLSQP", "MMA", "CCSAQ", "COBYLA"}) {
    for (const std::vector<double>& x0 : {std::vector<double>{0.1, 0.2}, {0.9, 0.9}, {0.05, 0.95}}) {
      StudySpec s = study(StudySpec::Kind::Optimize, "minimax");
      s.algorithm = alg;
      s.gradients = std::string(alg) == "COBYLA" ? "none" : "exact";
      s.max_evaluations = 400;
      s.xtol = 1e-7;
      s.ftol = 1e-10;
      s.start = x0;
      const Project p = analyticProject({s});
      AnalyticEvaluator ev;
      const auto ex = makeExecutor(1);
      const nlohmann::json r = runStudies(p, ev, {ex.get(), nullptr, nullptr});
      const auto& opt = r["studies"][0]["optimum"];
      ASSERT_TRUE(opt["feasible"].get<bool>()) << alg;
      EXPECT_NEAR(opt["x"][0].get<double>(), 0.5, 2e-3) << alg << " from " << x0[0] << "," << x0[1];
      EXPECT_NEAR(opt["x"][1].get<double>(), 0.5, 2e-3) << alg;
      EXPECT_NEAR(opt["gamma"].get<double>(), 0.13, 1e-4) << alg;
      // The history is a record of the run: evaluations numbered, iterations never decrease,
      // and the merit of each new iteration improves on the previous one.
      const auto& h = r["studies"][0]["history"];
      int last_it = -1;
      double last_merit = 1e300;
      for (const auto& e : h) {
        ASSERT_GE(e["iteration"].get<int>(), last_it);
        if (e["iteration"].get<int>() > last_it && e["feasible"].get<bool>()) {
          if (last_it >= 0) {
            EXPECT_LE(e["gamma"].get<double>(), last_merit + 1e-12);
          }
          last_merit = e["gamma"].get<double>();
        }
        last_it = e["iteration"].get<int>();
      }
    }
  }
}

TEST(Optimizer, WeightedAndEpsilonFormsHitTheirKnownSolutions) {
  // Weighted sum with weights (w, 1-w) of two unit quadratics: x = (w a + (1-w) c).
  StudySpec w = study(StudySpec::Kind::Optimize, "weighted");
  w.mode = "weighted";
  w.weights = {0.25, 0.75};
  w.max_evaluations = 200;
  w.xtol = 1e-8;
  // epsilon: minimise f1 s.t. f0 <= 0.13: the minimax point (0.5, 0.5) again.
  StudySpec e = study(StudySpec::Kind::Optimize, "epsilon");
  e.mode = "epsilon";
  e.epsilon_objective = 1;
  e.epsilon = {0.13, 0.0};
  e.max_evaluations = 200;
  e.xtol = 1e-8;
  const Project p = analyticProject({w, e});
  AnalyticEvaluator ev;
  const auto ex = makeExecutor(1);
  const nlohmann::json r = runStudies(p, ev, {ex.get(), nullptr, nullptr});
  const auto& xw = r["studies"][0]["optimum"]["x"];
  EXPECT_NEAR(xw[0].get<double>(), 0.25 * 0.2 + 0.75 * 0.8, 1e-4);
  EXPECT_NEAR(xw[1].get<double>(), 0.25 * 0.7 + 0.75 * 0.3, 1e-4);
  const auto& xe = r["studies"][1]["optimum"]["x"];
  EXPECT_NEAR(xe[0].get<double>(), 0.5, 1e-3);
  EXPECT_NEAR(xe[1].get<double>(), 0.5, 1e-3);
}

TEST(Optimizer, FailedDesignsAreInfeasibleAndTheRunBacktracks) {
  // Minimise |x - c|^2 (optimum x0 = 0.8) where every design with x0 > 0.6 fails: the run must end
  // on a design that evaluated, with no NaN passed on, better than the start.
  AnalyticEvaluator ev;
  Problem pr(ev, Normalisation::None);
  pr.setReference(pr.at({0.1, 0.2}, false));
  std::map<std::string, DesignEvaluation> failed;
  long failures = 0;
  const DesignFunction f = [&](const std::vector<double>& x, bool g) -> const DesignEvaluation& {
    if (x[0] > 0.6) {
      ++failures;
      DesignEvaluation e;
      e.x = x;
      e.cause = "test failure region";
      return failed[std::to_string(x[0]) + "," + std::to_string(x[1])] = e;
    }
    return pr.at(x, g);
  };
  for (const char* alg : {"SLSQP", "MMA", "CCSAQ"}) {
    OptimizerSettings s;
    s.mode = "weighted";
    s.weights = {0.0, 1.0};
    s.algorithm = alg;
    s.max_evaluations = 100;
    const OptimizerRun r = runOptimizer(2, f, s, {0.1, 0.2});
    ASSERT_TRUE(r.ok) << alg << ": " << r.cause;
    ASSERT_TRUE(r.optimum.ok) << alg;
    EXPECT_LE(r.optimum.x[0], 0.6) << alg;
    EXPECT_LT(r.merit, r.history.front().merit) << alg;
    EXPECT_TRUE(std::isfinite(r.merit)) << alg;
  }
  EXPECT_GT(failures, 0) << "the test did not reach the failure region";
  // A failed start ends the run with the cause.
  OptimizerSettings s;
  const OptimizerRun r = runOptimizer(2, f, s, {0.9, 0.5});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.cause.find("test failure region"), std::string::npos) << r.cause;
}

TEST(Studies, ParetoFrontLiesOnTheExactFrontAndNoSweepPointDominatesIt) {
  StudySpec sw = study(StudySpec::Kind::Sweep, "map");
  sw.sample = "grid";
  sw.points = 21;
  StudySpec pa = study(StudySpec::Kind::Pareto, "front");
  pa.points = 9;
  pa.max_evaluations = 200;
  pa.xtol = 1e-8;
  pa.ftol = 1e-12;
  const Project p = analyticProject({sw, pa});
  AnalyticEvaluator ev;
  const auto ex = makeExecutor(1);
  const nlohmann::json r = runStudies(p, ev, {ex.get(), nullptr, nullptr});
  const auto& sweep = r["studies"][0];
  EXPECT_EQ(sweep["counts"]["total"].get<int>(), 21 * 21);
  EXPECT_EQ(sweep["counts"]["failed"].get<int>(), 21);  // the column x0 = 1 (failure region x0 > 0.95)
  for (const auto& pt : sweep["points"])
    if (pt["status"] == "failed") {
      EXPECT_GT(pt["x"][0].get<double>(), 0.95);
      EXPECT_NE(pt["cause"].get<std::string>().find("failure region"), std::string::npos);
    }
  const auto& front = r["studies"][1]["points"];
  ASSERT_EQ(front.size(), 9u);
  double last_f0 = -1;
  for (const auto& pt : front) {
    ASSERT_EQ(pt["status"], "ok") << pt.dump();
    EXPECT_LT(distanceToFront(pt["x"]), 2e-3) << pt["x"].dump();
    // On the exact front sqrt(f0) + sqrt(f1) = |c - a|.
    EXPECT_NEAR(std::sqrt(pt["f"][0].get<double>()) + std::sqrt(pt["f"][1].get<double>()), std::sqrt(0.52), 2e-3);
    EXPECT_GT(pt["f"][0].get<double>(), last_f0 - 1e-9);  // ordered along the front
    last_f0 = pt["f"][0];
    for (const auto& sp : sweep["points"]) {
      if (!sp["feasible"].get<bool>()) continue;
      const bool dominates = sp["f"][0].get<double>() < pt["f"][0].get<double>() - 1e-6 &&
                             sp["f"][1].get<double>() < pt["f"][1].get<double>() - 1e-6;
      EXPECT_FALSE(dominates) << "sweep point " << sp["x"].dump() << " dominates front point " << pt["x"].dump();
    }
  }
  // The sweep's own non-dominated points lie close to the exact front (grid spacing 0.05).
  // (A grid point two spacings off the segment can still be non-dominated among the grid points.)
  for (size_t i : sweep["nondominated"].get<std::vector<size_t>>())
    EXPECT_LT(distanceToFront(sweep["points"][i]["x"]), 0.1);
}

TEST(Studies, MultistartConvergesToOneOptimumAndAgreesWithTheSweep) {
  StudySpec sw = study(StudySpec::Kind::Sweep, "map");
  sw.points = 64;
  StudySpec ms = study(StudySpec::Kind::Multistart, "starts");
  ms.starts = 8;
  ms.max_evaluations = 200;
  ms.xtol = 1e-7;
  ms.global = "ISRES";
  ms.global_evaluations = 3000;
  const Project p = analyticProject({sw, ms});
  AnalyticEvaluator ev;
  const auto ex = makeExecutor(1);
  const nlohmann::json r = runStudies(p, ev, {ex.get(), nullptr, nullptr});
  const auto& m = r["studies"][1];
  ASSERT_EQ(m["runs"].size(), 9u);
  // The convex problem has one optimum: every gradient run ends in cluster 0 at the midpoint.
  ASSERT_GE(m["clusters"].size(), 1u);
  EXPECT_NEAR(m["clusters"][0]["x"][0].get<double>(), 0.5, 2e-3);
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(m["runs"][i]["cluster"], 0) << m["runs"][i].dump();
  EXPECT_TRUE(m["agrees_with_sweep"].get<bool>());
  // The global method gets near it too (stochastic, seeded by the optimizer: the clock's seed
  // gave 0.135 now and then, outside this band).
  EXPECT_NEAR(m["runs"][8]["end"]["gamma"].get<double>(), 0.13, 5e-3);
  // ... and a second run of the project gives the same numbers.
  const nlohmann::json again = runStudies(p, ev, {ex.get(), nullptr, nullptr});
  EXPECT_EQ(again["studies"][1]["runs"][8]["end"].dump(), m["runs"][8]["end"].dump());
}

TEST(Studies, ProcessPoolGivesTheSerialNumbers) {
  StudySpec sw = study(StudySpec::Kind::Sweep, "map");
  sw.sample = "halton";
  sw.points = 40;
  StudySpec ms = study(StudySpec::Kind::Multistart, "starts");
  ms.starts = 5;
  const Project p = analyticProject({sw, ms});
  nlohmann::json res[3];
  int k = 0;
  for (int jobs : {1, 2, 3}) {
    AnalyticEvaluator ev;
    const auto ex = makeExecutor(jobs);
    res[k] = runStudies(p, ev, {ex.get(), nullptr, nullptr});
    stripTimes(res[k]);
    res[k].erase("evaluations_computed");  // counts the caller's own evaluations only
    ++k;
  }
  EXPECT_EQ(res[0].dump(), res[1].dump());
  EXPECT_EQ(res[0].dump(), res[2].dump());
}

TEST(Studies, ResumeFromTheJournalComputesNothingAgainAndGivesTheSameResults) {
  const std::string dir = ::testing::TempDir() + "/camber-journal-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  StudySpec sw = study(StudySpec::Kind::Sweep, "map");
  sw.points = 20;
  StudySpec op = study(StudySpec::Kind::Optimize, "minimax");
  const Project p = analyticProject({sw, op});
  nlohmann::json first, second;
  long computed_first = 0;
  {
    AnalyticEvaluator ev;
    Journal j(dir + "/journal.jsonl", p.hash, false);
    const auto ex = makeExecutor(2);
    first = runStudies(p, ev, {ex.get(), &j, nullptr});
    computed_first = first["evaluations_computed"];
  }
  {
    // A torn last line (a kill inside a write) is ignored.
    std::FILE* f = std::fopen((dir + "/journal.jsonl").c_str(), "a");
    std::fputs("{\"evaluation\": {\"x\": [0.1", f);
    std::fclose(f);
    AnalyticEvaluator ev;
    Journal j(dir + "/journal.jsonl", p.hash, true);
    const auto ex = makeExecutor(1);
    second = runStudies(p, ev, {ex.get(), &j, nullptr});
    EXPECT_EQ(ev.calls, 0);
  }
  EXPECT_GT(computed_first, 0);  // the sweep's points were computed by the workers
  {
    std::ifstream in(dir + "/journal.jsonl");
    long lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    EXPECT_GT(lines, 1 + 20 + 5) << "header, 20 sweep points and their products, the optimizer's evaluations";
  }
  EXPECT_EQ(second["evaluations_computed"].get<long>(), 0);
  stripTimes(first);
  stripTimes(second);
  first.erase("evaluations_computed");  // what this process computed: all, then none
  second.erase("evaluations_computed");
  for (auto* r : {&first, &second})
    for (auto& st : (*r)["studies"]) st.erase("simulations");
  EXPECT_EQ(first.dump(), second.dump());
  // Without --resume an existing journal is refused; a journal of another project too.
  EXPECT_THROW({ Journal j(dir + "/journal.jsonl", p.hash, false); }, InputError);
  EXPECT_THROW({ Journal j(dir + "/journal.jsonl", "other", true); }, InputError);
}

TEST(Studies, SamplesCoverTheBoxAndNondominatedIsExact) {
  for (const char* kind : {"sobol", "halton"}) {
    const auto s = sampleDesignSpace(kind, 3, 256);
    ASSERT_EQ(s.size(), 256u);
    // Every octant of [0,1]^3 holds 32 +- 8 points (low discrepancy, not clumped).
    int count[8] = {0};
    for (const auto& x : s) {
      for (double v : x) ASSERT_TRUE(v >= 0 && v < 1);
      count[(x[0] >= 0.5) + 2 * (x[1] >= 0.5) + 4 * (x[2] >= 0.5)]++;
    }
    for (int c : count) EXPECT_NEAR(c, 32, 8) << kind;
  }
  EXPECT_EQ(sampleDesignSpace("grid", 2, 3).size(), 9u);
  const std::vector<std::vector<double>> f = {{1, 5}, {2, 2}, {3, 3}, {5, 1}, {2, 2.5}, {0.5, 6}};
  EXPECT_EQ(nondominated(f), (std::vector<size_t>{0, 1, 3, 5}));
}

TEST(Studies, NormalisationInitialMakesTheStartZeroAndScalesGradients) {
  AnalyticEvaluator ev;
  Problem pr(ev, Normalisation::Initial);
  const DesignEvaluation& e0 = pr.at({0.1, 0.2}, true);
  pr.setReference(e0);
  const DesignEvaluation& e = pr.at({0.3, 0.4}, true);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(e.f[i], (e.psi[i] - e0.psi[i]) / std::abs(e0.psi[i]), 1e-15);
    for (size_t j = 0; j < 2; ++j) EXPECT_NEAR(e.df[i][j], e.dpsi[i][j] / std::abs(e0.psi[i]), 1e-15);
  }
  EXPECT_EQ(pr.at({0.1, 0.2}, true).f[0], 0.0);
  // Served from the cache: the same object, no new evaluation; value and sensitivity runs apart.
  const long calls = ev.calls;
  EXPECT_EQ(&pr.at({0.3, 0.4}, true), &e);
  EXPECT_NE(&pr.at({0.3, 0.4}, false), &e);
  EXPECT_EQ(ev.calls, calls + 1);
}

}  // namespace
}  // namespace camber
