// Vehicle benchmarks (Google Benchmark) on the bundled coach, models/coach/coach.json.
//
//   rhs/coach/<maneuver>   one right-hand-side evaluation (camber::MultibodyOde::rhs) at the
//                          maneuver's starting state: steady straight running in equilibrium.
//   rhs-integrated/coach/<maneuver>   the mean cost of the RHS calls CVODES makes while it
//                          integrates the maneuver (with the Newton corrections of the position
//                          problem at trial states); counters us_per_rhs, newton_avg.
//   stage/coach/<stage>    the stages of one evaluation separately (step-steer start state).
//   sim/coach/<maneuver>   wall time of the whole run as `camber simulate --maneuver` makes it
//                          (equilibrium, integration, output channels), counters: steps, RHS
//                          evaluations, simulated seconds and simulated / wall time (x_realtime).
//   process/coach/<maneuver>   the whole `camber simulate <coach> --maneuver <m> --out <csv>`
//                          process with its default outputs (issue 11's measure): its CPU time
//                          (user + system, from wait4) as cpu_s, the best of the iterations as
//                          best_cpu_s, and simulated seconds per best CPU second (x_realtime_cpu).
//
// Run: ./build/bench/bench_vehicle [--benchmark_filter=sim/]
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <deque>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"

namespace {

struct Case {
  std::string name;
  camber::Maneuver maneuver;
  camber::Model model;  // the coach as the maneuver drives it
};

std::deque<Case>& cases() {
  static std::deque<Case> store;
  return store;
}

// The maneuver's starting state: assembled, then steady straight running at its speed.
void startState(camber::Data<double>& d, const camber::Maneuver& man) {
  const camber::SimulationOptions o = camber::maneuverOptions(man);
  camber::assemble(d, o.t_start, o.solver);
  camber::EquilibriumOptions eo;
  eo.speed = o.equilibrium_speed;
  camber::solveEquilibrium(d, eo);
}

void benchRhs(benchmark::State& state, const Case* c) {
  camber::bench::benchRhsAt(state, c->model, [c](camber::Data<double>& d) { startState(d, c->maneuver); });
}

void benchRhsIntegrated(benchmark::State& state, const Case* c) {
  const camber::SimulationOptions o = camber::maneuverOptions(c->maneuver);
  camber::bench::benchRhsIntegrated(state, c->model, [c](camber::Data<double>& d) { startState(d, c->maneuver); },
                                    o.integrator, o.t_start, o.t_end);
}

void benchSim(benchmark::State& state, const Case* c) {
  const camber::SimulationOptions o = camber::maneuverOptions(c->maneuver);
  const camber::SimulationResult res = camber::bench::benchSimulate(state, c->model, o);
  state.counters["jac_evals"] = static_cast<double>(res.stats.jac_evals);
}

void benchProcess(benchmark::State& state, const Case* c) {
  const std::string root = CAMBER_SOURCE_DIR;
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("camber-bench-" + std::to_string(getpid()) + ".csv");
  const std::vector<std::string> args = {CAMBER_EXECUTABLE, "simulate", root + "/models/coach/coach.json", "--maneuver",
                                         root + "/models/maneuvers/" + c->name + ".json", "--out", out.string()};
  double best = 1e300, total = 0;
  try {
    for (auto _ : state) {
      const double cpu = camber::bench::processCpuSeconds(args);
      best = std::min(best, cpu);
      total += cpu;
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(out.string().substr(0, out.string().size() - 4) + ".units.json", ec);
  const camber::SimulationOptions o = camber::maneuverOptions(c->maneuver);
  state.counters["cpu_s"] = total / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["best_cpu_s"] = best;
  state.counters["x_realtime_cpu"] = (o.t_end - o.t_start) / best;
}

void registerAll() {
  const std::string root = CAMBER_SOURCE_DIR;
  const camber::Model coach = camber::loadModel(root + "/models/coach/coach.json");
  for (const char* stem : {"step-steer", "speed-bumps"}) {
    const camber::Maneuver man = camber::loadManeuver(root + "/models/maneuvers/" + stem + ".json");
    cases().push_back({stem, man, camber::applyManeuver(coach, man)});
  }
  for (const Case& c : cases())
    benchmark::RegisterBenchmark(("rhs/coach/" + c.name).c_str(), benchRhs, &c)->Unit(benchmark::kMicrosecond);
  for (const Case& c : cases())
    benchmark::RegisterBenchmark(("rhs-integrated/coach/" + c.name).c_str(), benchRhsIntegrated, &c)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  const Case* steer = &cases().front();
  const camber::bench::Prepare start = [steer](camber::Data<double>& d) { startState(d, steer->maneuver); };
  for (const auto& [label, stage] : camber::bench::kStages)
    benchmark::RegisterBenchmark((std::string("stage/coach/") + label).c_str(), camber::bench::benchStage,
                                 &steer->model, stage, start)
        ->Unit(benchmark::kMicrosecond);
  for (const Case& c : cases())
    benchmark::RegisterBenchmark(("sim/coach/" + c.name).c_str(), benchSim, &c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(3);
  for (const Case& c : cases())
    benchmark::RegisterBenchmark(("process/coach/" + c.name).c_str(), benchProcess, &c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(5);
}

}  // namespace

int main(int argc, char** argv) { return camber::bench::benchMain(argc, argv, "bench_vehicle", registerAll); }
