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
//
// Run: ./build/bench/bench_vehicle [--benchmark_filter=sim/]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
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
}

}  // namespace

int main(int argc, char** argv) { return camber::bench::benchMain(argc, argv, "bench_vehicle", registerAll); }
