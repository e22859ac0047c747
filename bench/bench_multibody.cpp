// Multibody benchmarks (Google Benchmark).
//
//   rhs/<model>   one right-hand-side evaluation of the equations of motion exactly as CVODES
//                 calls it (camber::MultibodyOde::rhs on an assembled Data<double>, state from
//                 MultibodyOde::stateVector), for every models/benchmarks/*.json and for an
//                 in-memory IFToMM A02 four-bar with N = 12 windows (2N+1 = 25 rods).
//   rhs-integrated/<model>  the mean cost of the RHS evaluations CVODES makes while it
//                 integrates the reference run (closed loops: with the Newton corrections of
//                 the position problem at trial states); counters us_per_rhs, newton_avg.
//   stage/<model>/<stage>  the stages of one evaluation separately (four-bar N = 12 and 40).
//   sim/<model>   wall time of a full camber::simulate() of every bundled model with the
//                 options of its "run" block (study_t_end when present, else t_end; dt_out;
//                 rtol; atol), with counters: integrator steps, RHS evaluations, simulated
//                 seconds and the ratio simulated / wall time ("x_realtime").
//
// Run: ./build-bench/bench/bench_multibody [--benchmark_filter=rhs/]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/forces/force_elements.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"
#include "bench_support.hpp"

namespace {

namespace fs = std::filesystem;
using camber::bench::Stage;

// Models must outlive the benchmarks that point at them (Data keeps a Model pointer).
std::deque<camber::Model>& modelStore() {
  static std::deque<camber::Model> store;
  return store;
}

// The reference run of a model file: its "run" block, as `camber study` reads it.
struct RunSpec {
  double t_end = 10.0, dt_out = 0.01, rtol = 1e-7, atol = 1e-9;
};

RunSpec runSpec(const nlohmann::json& doc) {
  RunSpec r;
  if (!doc.contains("run")) return r;
  const nlohmann::json& run = doc["run"];
  r.t_end = run.value("study_t_end", run.value("t_end", r.t_end));
  r.dt_out = run.value("dt_out", r.dt_out);
  r.rtol = run.value("rtol", r.rtol);
  r.atol = run.value("atol", r.atol);
  return r;
}

// tools/make_benchmarks.py rod_inertia(): slender prism of length L, square section a x a,
// along the unit vector `axis`, about its centre of mass: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz].
std::vector<double> rodInertia(double m, double L, double a, const std::array<double, 3>& e) {
  const double il = m * (2 * a * a) / 12.0;
  const double it = m * (L * L + a * a) / 12.0;
  double I[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I[i][j] = (i == j ? it : 0.0) + (il - it) * e[i] * e[j];
  return {I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]};
}

// "v3" etc. (appending avoids GCC 12's false -Wrestrict on literal + std::string at -O3).
std::string indexed(const char* prefix, int i) {
  std::string s(prefix);
  s += std::to_string(i);
  return s;
}

// IFToMM A02 N four-bar, the same construction as fourbar(N) in tools/make_benchmarks.py:
// N+1 vertical 1 m rods on ground pins, N horizontal rods pinned on their tops, and N cut
// revolute joints (child already attached) closing each window. 2N+1 bodies.
nlohmann::json fourBar(int N) {
  using nlohmann::json;
  json bodies = json::array(), joints = json::array();
  for (int i = 0; i <= N; ++i) {
    const double x = i;
    bodies.push_back({{"name", indexed("v", i)}, {"mass", 1.0}, {"com", {x, 0.5, 0.0}},
                      {"inertia", rodInertia(1, 1, 0.0, {0, 1, 0})},
                      {"shape", {{"type", "box"}, {"size", {0.02, 1.0, 0.02}}}}});
    joints.push_back({{"name", indexed("pin", i)}, {"type", "revolute"}, {"parent", "ground"},
                      {"child", indexed("v", i)}, {"point", {x, 0.0, 0.0}}, {"axis", {0, 0, 1}}});
  }
  for (int j = 0; j < N; ++j) {
    const double x = j;
    bodies.push_back({{"name", indexed("h", j)}, {"mass", 1.0}, {"com", {x + 0.5, 1.0, 0.0}},
                      {"inertia", rodInertia(1, 1, 0.0, {1, 0, 0})},
                      {"shape", {{"type", "box"}, {"size", {1.0, 0.02, 0.02}}}}});
    joints.push_back({{"name", indexed("top", j)}, {"type", "revolute"},
                      {"parent", indexed("v", j)}, {"child", indexed("h", j)},
                      {"point", {x, 1.0, 0.0}}, {"axis", {0, 0, 1}}});
  }
  for (int j = 0; j < N; ++j) {
    const double x = j + 1;
    joints.push_back({{"name", indexed("close", j)}, {"type", "revolute"},
                      {"parent", indexed("h", j)}, {"child", indexed("v", j + 1)},
                      {"point", {x, 1.0, 0.0}}, {"axis", {0, 0, 1}}});
  }
  // Top of the first rod moving at 1 m/s along +x: rotation about +z at -1 rad/s.
  joints[0]["initial_rate"] = {{"angle", -1.0}};
  return {{"name", "A02 four-bar N=" + std::to_string(N)},
          {"description", "IFToMM A02: " + std::to_string(N) + " windows of 2N+1 = " +
                              std::to_string(2 * N + 1) + " rods (1 m, 1 kg), starting upright with B0 at 1 m/s."},
          {"units", "SI"},
          {"gravity", {0, -9.81, 0}},
          {"bodies", bodies},
          {"joints", joints},
          {"run", {{"t_end", N == 2 ? 10.0 : 20.0}, {"dt_out", 0.01}, {"rtol", N == 2 ? 1e-9 : 1e-8},
                   {"atol", N == 2 ? 1e-11 : 1e-10}}}};
}

// One RHS evaluation as CVODES makes it, at the assembled initial state.
void benchRhs(benchmark::State& state, const camber::Model* m) {
  camber::PartitionInfo info;
  if (!camber::bench::benchRhsAt(state, *m, [&info](camber::Data<double>& d) { info = camber::assemble(d); })) return;
  state.counters["rows"] = m->ncons();
  state.counters["rank"] = info.rank;
  state.counters["dof"] = info.dof();
}

void benchRhsIntegrated(benchmark::State& state, const camber::Model* m, RunSpec run) {
  camber::IntegratorOptions io;
  io.rtol = run.rtol;
  io.atol = run.atol;
  camber::bench::benchRhsIntegrated(state, *m, [](camber::Data<double>& d) { camber::assemble(d); }, io, 0.0, run.t_end);
}

// A full simulation with the model's reference run.
void benchSim(benchmark::State& state, const camber::Model* m, RunSpec run) {
  camber::SimulationOptions opt;
  opt.t_end = run.t_end;
  opt.dt_out = run.dt_out;
  opt.integrator.rtol = run.rtol;
  opt.integrator.atol = run.atol;
  const camber::SimulationResult res = camber::bench::benchSimulate(state, *m, opt);
  // cv_rhs: CVODES' own count of RHS calls (including those of its difference-quotient Jacobians).
  state.counters["cv_rhs"] = static_cast<double>(res.stats.rhs_evals);
  state.counters["repart"] = static_cast<double>(res.repartitions);
}

// Full simulations are repeated a few times (the reported time is their mean).
constexpr int kSimIterations = 3;

void registerAll() {
  const fs::path dir = fs::path(CAMBER_SOURCE_DIR) / "models" / "benchmarks";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());

  struct Entry {
    std::string stem;
    const camber::Model* model;
    RunSpec run;
  };
  std::vector<Entry> entries;
  for (const fs::path& f : files) {
    try {
      modelStore().push_back(camber::loadModel(f.string()));
      entries.push_back({f.stem().string(), &modelStore().back(), runSpec(camber::JsonIn::parseFile(f.string()))});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_multibody: skipping %s: %s\n", f.string().c_str(), e.what());
    }
  }
  // The 25-body closed-loop mechanism, built in memory.
  const nlohmann::json fb12 = fourBar(12);
  modelStore().push_back(camber::buildModel(fb12, "fourbar-n12"));
  const camber::Model* fb12_model = &modelStore().back();

  for (const Entry& e : entries)
    benchmark::RegisterBenchmark(("rhs/" + e.stem).c_str(), benchRhs, e.model)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("rhs/a02-four-bar-n12", benchRhs, fb12_model)->Unit(benchmark::kMicrosecond);

  const RunSpec fb12_run = runSpec(fb12);
  for (const Entry& e : entries)
    benchmark::RegisterBenchmark(("rhs-integrated/" + e.stem).c_str(), benchRhsIntegrated, e.model, e.run)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  benchmark::RegisterBenchmark("rhs-integrated/a02-four-bar-n12", benchRhsIntegrated, fb12_model, fb12_run)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);

  // Stage breakdown for the two larger closed-loop mechanisms, at the assembled state.
  const camber::bench::Prepare assembled = [](camber::Data<double>& d) { camber::assemble(d); };
  std::vector<std::pair<std::string, const camber::Model*>> staged = {{"a02-four-bar-n12", fb12_model}};
  for (const Entry& e : entries)
    if (e.stem == "a02-four-bar-n40") staged.emplace_back(e.stem, e.model);
  for (const auto& [stem, model] : staged)
    for (const auto& [label, stage] : camber::bench::kStages)
      benchmark::RegisterBenchmark(("stage/" + stem + "/" + label).c_str(), camber::bench::benchStage, model, stage,
                                   assembled)
          ->Unit(benchmark::kMicrosecond);

  for (const Entry& e : entries)
    benchmark::RegisterBenchmark(("sim/" + e.stem).c_str(), benchSim, e.model, e.run)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(kSimIterations);
}

}  // namespace

int main(int argc, char** argv) { return camber::bench::benchMain(argc, argv, "bench_multibody", registerAll); }
