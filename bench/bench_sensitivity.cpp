// Sensitivity benchmarks (Google Benchmark) on the bundled coach, models/coach/coach.json, for the
// 19 design parameters of the paper's Table 1 and both coach maneuvers (whole runs as `camber
// simulate --maneuver` / `camber sensitivity` make them: equilibrium start, integration, output).
//
//   plain/coach/<maneuver>        the simulation alone (the unit of the ratios below).
//   dd19/coach/<maneuver>         simulation with the 19 state sensitivities by direct
//                                 differentiation (ADOL-C traceless vector mode + CVODES,
//                                 SensitivityMethod::ImplicitDynamics).
//   fd-forward20/coach/<maneuver> forward finite differences: the nominal run and one run per
//                                 parameter at b + h (20 simulations, h = 1e-6 |b|).
//   fd-central39/coach/<maneuver> central finite differences: the nominal run and two per
//                                 parameter at b ± h (39 simulations as counted by the paper,
//                                 h = 1e-4 |b|; the nominal run is not needed by the formula but
//                                 gives the states).
//   dd-method/coach/step-steer    SensitivityMethod::FullAD and ::Tape against ImplicitDynamics,
//                                 19 parameters (time: the other method's run).
//
// Counters: wall_s (one evaluation), ratio_to_plain (wall_s / median wall time of 3 plain runs of
// the same maneuver, measured outside the timed region), runs, steps (integrator steps summed
// over the runs). The expensive benchmarks run once (Iterations(1)).
// Perturbed runs change the parameter in a copy of the maneuver's model (Model::setParameter),
// so the finite differences pay for simulations only, not for re-reading the model file.
//
// Run: ./build/bench/bench_sensitivity [--benchmark_filter=step-steer]
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

namespace {

const std::vector<std::string> kTable1 = {"k_f",   "l0_f",  "c1_f",  "c2_f",     "c3_f",     "c4_f",     "v11_f",
                                          "v22_f", "k_r",   "l0_r",  "c1_r",     "c2_r",     "c3_r",     "c4_r",
                                          "v11_r", "v22_r", "k_stab_f", "k_stab_r", "k_torsion"};

struct Case {
  std::string name;
  camber::Model model;  // the coach as the maneuver drives it
  camber::SimulationOptions options;
  std::vector<int> params;  // Table 1, in its order
};

std::deque<Case>& cases() {
  static std::deque<Case> store;
  return store;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Median wall time of 3 plain runs of the case (cached; outside every timed region).
double plainSeconds(const Case* c) {
  static std::map<const Case*, double> cache;
  auto it = cache.find(c);
  if (it != cache.end()) return it->second;
  std::vector<double> w;
  for (int i = 0; i < 3; ++i) {
    const auto w0 = std::chrono::steady_clock::now();
    const camber::SimulationResult r = camber::simulate(c->model, c->options);
    benchmark::DoNotOptimize(r.channels.data());
    w.push_back(seconds(w0));
  }
  std::sort(w.begin(), w.end());
  return cache[c] = w[1];
}

void report(benchmark::State& state, const Case* c, double wall_total, double runs, double steps) {
  const double n = static_cast<double>(state.iterations());
  const double wall = wall_total / n;
  state.counters["wall_s"] = wall;
  state.counters["ratio_to_plain"] = wall / plainSeconds(c);
  state.counters["runs"] = runs;
  state.counters["steps"] = steps;
}

void benchPlain(benchmark::State& state, const Case* c) {
  double wall = 0, steps = 0;
  try {
    plainSeconds(c);
    for (auto _ : state) {
      const auto w0 = std::chrono::steady_clock::now();
      const camber::SimulationResult r = camber::simulate(c->model, c->options);
      wall += seconds(w0);
      steps = static_cast<double>(r.stats.steps);
      benchmark::DoNotOptimize(r.channels.data());
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  report(state, c, wall, 1, steps);
}

void benchDirect(benchmark::State& state, const Case* c) {
  double wall = 0, steps = 0, sens_rhs = 0;
  try {
    plainSeconds(c);
    for (auto _ : state) {
      const auto w0 = std::chrono::steady_clock::now();
      const camber::SensitivityResult r = camber::simulateWithSensitivities(c->model, c->options, c->params);
      wall += seconds(w0);
      steps = static_cast<double>(r.simulation.stats.steps);
      sens_rhs = static_cast<double>(r.simulation.stats.sens_rhs_evals);
      benchmark::DoNotOptimize(r.values.data());
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  report(state, c, wall, 1, steps);
  state.counters["params"] = static_cast<double>(c->params.size());
  state.counters["sens_rhs_evals"] = sens_rhs;
}

// Finite differences of whole simulations: the nominal run, then one (forward) or two (central)
// runs per parameter with only that parameter changed by h = rel_step |b|.
void benchFiniteDifferences(benchmark::State& state, const Case* c, bool central, double rel_step) {
  double wall = 0, steps = 0, runs = 0;
  try {
    plainSeconds(c);
    for (auto _ : state) {
      steps = runs = 0;
      const auto w0 = std::chrono::steady_clock::now();
      auto run = [&](const camber::Model& m) {
        const camber::SimulationResult r = camber::simulate(m, c->options);
        steps += static_cast<double>(r.stats.steps);
        runs += 1;
        benchmark::DoNotOptimize(r.channels.data());
      };
      run(c->model);
      for (int p : c->params) {
        const double b = c->model.parameters[static_cast<size_t>(p)].value;
        const double h = rel_step * (b != 0 ? std::abs(b) : 1.0);
        camber::Model m = c->model;
        m.setParameter(p, b + h);
        run(m);
        if (central) {
          m.setParameter(p, b - h);
          run(m);
        }
      }
      wall += seconds(w0);
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  report(state, c, wall, runs, steps);
  state.counters["rel_step"] = rel_step;
}

// Another method (FullAD, Tape) against ImplicitDynamics on the same 19 parameters: manual time
// is the other method's run; counters give both wall times, their ratio and the largest
// difference between the two
// methods' coordinate sensitivities (q.*), relative to each channel's largest value, over the
// channels a parameter really moves (|b| max|dq/db| >= 1e-6 m or rad: a driven or decoupled
// coordinate has sensitivities at round-off level, 1e-13 and below, whose relative difference
// means nothing).
void benchMethods(benchmark::State& state, const Case* c, camber::SensitivityMethod other) {
  try {
    plainSeconds(c);
    for (auto _ : state) {
      auto w0 = std::chrono::steady_clock::now();
      const camber::SensitivityResult implicit =
          camber::simulateWithSensitivities(c->model, c->options, c->params, camber::SensitivityMethod::ImplicitDynamics);
      const double w_implicit = seconds(w0);
      w0 = std::chrono::steady_clock::now();
      const camber::SensitivityResult other_run = camber::simulateWithSensitivities(c->model, c->options, c->params, other);
      const double w_other = seconds(w0);
      state.SetIterationTime(w_other);
      double worst = 0;
      for (size_t j = 0; j < c->params.size(); ++j)
        for (size_t k = 0; k < implicit.names.size(); ++k) {
          if (implicit.names[k].rfind("q.", 0) != 0) continue;
          const std::vector<double>& a = implicit.values[j][k];
          const std::vector<double>* b = other_run.find(j, implicit.names[k]);
          if (!b || b->size() != a.size()) throw std::runtime_error("the two methods' channels differ");
          double scale = 0, diff = 0;
          for (size_t i = 0; i < a.size(); ++i) {
            scale = std::max(scale, std::abs(a[i]));
            diff = std::max(diff, std::abs(a[i] - (*b)[i]));
          }
          const double b_abs = std::abs(c->model.parameters[static_cast<size_t>(c->params[j])].value);
          if (b_abs * scale >= 1e-6) worst = std::max(worst, diff / scale);
        }
      state.counters["implicit_s"] = w_implicit;
      state.counters["other_s"] = w_other;
      state.counters["other_over_implicit"] = w_other / w_implicit;
      state.counters["ratio_to_plain"] = w_other / plainSeconds(c);
      state.counters["implicit_ratio_to_plain"] = w_implicit / plainSeconds(c);
      state.counters["steps_implicit"] = static_cast<double>(implicit.simulation.stats.steps);
      state.counters["steps_other"] = static_cast<double>(other_run.simulation.stats.steps);
      if (other == camber::SensitivityMethod::Tape) {
        state.counters["tapes"] = static_cast<double>(other_run.tapes);
        state.counters["tape_replays"] = static_cast<double>(other_run.tape_replays);
      }
      state.counters["max_rel_diff_q"] = worst;
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void registerAll() {
  const std::string root = CAMBER_SOURCE_DIR;
  const camber::Model coach = camber::loadModel(root + "/models/coach/coach.json");
  for (const char* stem : {"step-steer", "speed-bumps"}) {
    const camber::Maneuver man = camber::loadManeuver(root + "/models/maneuvers/" + stem + ".json");
    Case c{stem, camber::applyManeuver(coach, man), camber::maneuverOptions(man), {}};
    c.params = camber::selectParameters(c.model, kTable1);
    cases().push_back(std::move(c));
  }
  for (const Case& c : cases()) {
    const Case* p = &c;
    benchmark::RegisterBenchmark(("plain/coach/" + c.name).c_str(), benchPlain, p)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->Iterations(3);
    benchmark::RegisterBenchmark(("dd19/coach/" + c.name).c_str(), benchDirect, p)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->Iterations(1);
    benchmark::RegisterBenchmark(("fd-forward20/coach/" + c.name).c_str(), benchFiniteDifferences, p, false, 1e-6)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->Iterations(1);
    benchmark::RegisterBenchmark(("fd-central39/coach/" + c.name).c_str(), benchFiniteDifferences, p, true, 1e-4)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->Iterations(1);
  }
  for (auto [name, method] : {std::pair{"full-ad", camber::SensitivityMethod::FullAD},
                               std::pair{"tape", camber::SensitivityMethod::Tape}})
    benchmark::RegisterBenchmark((std::string("dd-method/coach/step-steer/") + name + "-vs-implicit").c_str(),
                                 benchMethods, &cases().front(), method)
        ->Unit(benchmark::kSecond)
        ->UseManualTime()
        ->Iterations(1);
}

}  // namespace

int main(int argc, char** argv) { return camber::bench::benchMain(argc, argv, "bench_sensitivity", registerAll); }
