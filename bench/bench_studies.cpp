// Studies on the coach: the process-pool executor's throughput (a sweep with 1 and 2 worker
// processes: the target is >= 1.8x on 2 cores) and the cost of the min-max optimum with exact
// gradients against forward-difference gradients and a derivative-free method (COBYLA) on the
// paper's two-parameter problem (the target: exact gradients in <= 1/3 of the wall time of the
// best alternative). Wall time and CPU time are both reported; the comparison run is long
// (minutes): select it with --benchmark_filter=Minimax.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <sys/resource.h>

#include "engine/io/model_loader.hpp"
#include "engine/study/runner.hpp"

namespace {

using namespace camber;

const std::string kProjects = std::string(CAMBER_SOURCE_DIR) + "/models/projects/";

double childrenCpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The quick-start project reduced to the step steer, a box of 0.9-1.1 x (every design runs to the
// end) and one sweep of `points` Sobol points.
Project sweepProject(int points) {
  Project p = loadProject(kProjects + "quickstart.json");
  p.maneuvers.resize(1);
  p.design.default_lower = 0.9;
  p.design.default_upper = 1.1;
  StudySpec s;
  s.kind = StudySpec::Kind::Sweep;
  s.name = "map";
  s.points = points;
  p.studies = {s};
  return p;
}

void SweepThroughput(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const int points = 16;
  const Project p = sweepProject(points);
  const Model base = loadModel(p.model_file, p.overrides);
  double cpu_children = 0;
  for (auto _ : state) {
    VehicleEvaluator ve(p, designVariables(p, base, p.design.names));
    const auto ex = makeExecutor(jobs);
    const double c0 = childrenCpu();
    const nlohmann::json r = runStudies(p, ve, {ex.get(), nullptr, nullptr}, &ve);
    cpu_children += childrenCpu() - c0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points_per_s"] = benchmark::Counter(points * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["worker_cpu_s"] = cpu_children / static_cast<double>(state.iterations());
}
BENCHMARK(SweepThroughput)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

// The paper's min-max (l0_f, l0_r; both maneuvers) by one method; prints its cost and optimum.
void Minimax(benchmark::State& state) {
  const int method = static_cast<int>(state.range(0));
  const char* names[] = {"SLSQP exact gradients", "SLSQP forward differences", "COBYLA (derivative-free)"};
  Project p = loadProject(kProjects + "paper-2-parameters.json");
  StudySpec s;
  s.kind = StudySpec::Kind::Optimize;
  s.name = "minimax";
  s.max_evaluations = method == 2 ? 120 : 60;
  s.algorithm = method == 2 ? "COBYLA" : "SLSQP";
  s.gradients = method == 0 ? "exact" : method == 1 ? "forward-difference" : "none";
  p.studies = {s};
  const Model base = loadModel(p.model_file, p.overrides);
  for (auto _ : state) {
    VehicleEvaluator ve(p, designVariables(p, base, p.design.names));
    const auto ex = makeExecutor(1);
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const nlohmann::json r = runStudies(p, ve, {ex.get(), nullptr, nullptr}, &ve);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const auto& st = r["studies"][0];
    const auto& o = st["optimum"];
    // When did the run first come within 1e-3 (normalised) of its final merit?
    double t_reach = wall;
    int e_reach = 0;
    for (const auto& h : st["history"])
      if (h["feasible"].get<bool>() && h["gamma"].is_number() && h["gamma"].get<double>() <= o["gamma"].get<double>() + 1e-3) {
        t_reach = h["seconds"];
        e_reach = h["evaluation"];
        break;
      }
    std::printf("%-28s %s: %d evaluations, %ld simulations, %.1f s wall, %.1f s CPU; gamma %.6f at x = (%.4f, %.4f); "
                "within 1e-3 after %d evaluations, %.1f s\n",
                names[method], st["result"].get<std::string>().c_str(), st["evaluations"].get<int>(), st["simulations"].get<long>(),
                wall, cpu, o["gamma"].get<double>(), o["x"][0].get<double>(), o["x"][1].get<double>(), e_reach, t_reach);
    state.counters["evaluations"] = st["evaluations"].get<double>();
    state.counters["simulations"] = st["simulations"].get<double>();
    state.counters["gamma"] = o["gamma"].get<double>();
    state.counters["seconds_to_1e-3"] = t_reach;
  }
}
BENCHMARK(Minimax)->DenseRange(0, 2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
