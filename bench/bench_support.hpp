#pragma once
// Pieces shared by the benchmark programs: an ODE wrapper that times the RHS calls CVODES makes,
// and the stage-by-stage breakdown of one right-hand-side evaluation.
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/forces/force_elements.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber::bench {

// One process (args[0] the executable), its standard output discarded; returns its CPU time [s]
// (user + system, from wait4). Throws when it cannot start or does not exit with 0.
inline double processCpuSeconds(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  rusage u{};
  if (wait4(pid, &status, 0, &u) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(args[0] + " " + (args.size() > 1 ? args[1] : std::string()) + " failed");
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Supplement to rhs/: the mean cost of the RHS evaluations that CVODES really makes while it
// integrates the model's reference run (the integration loop of camber::simulate without the
// output recording and the partition health check). At CVODES' trial states the dependent
// coordinates of a closed loop start Newton from a first-order prediction off the last accepted
// step and need one or more corrections, which the assembled state of rhs/ does not.
class TimedOde : public camber::OdeSystem {
 public:
  explicit TimedOde(camber::MultibodyOde& ode, const camber::Data<double>& d) : ode_(ode), d_(d) {}
  int size() const override { return ode_.size(); }
  void rhs(double t, const double* y, double* ydot) override {
    const auto w0 = std::chrono::steady_clock::now();
    ode_.rhs(t, y, ydot);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    ++calls;
    newton += d_.newton_iterations;
  }
  double seconds = 0.0;
  long calls = 0, newton = 0;

 private:
  camber::MultibodyOde& ode_;
  const camber::Data<double>& d_;
};


// Prepares the state a stage benchmark evaluates at (assembled, or in equilibrium, ...).
using Prepare = std::function<void(camber::Data<double>&)>;

// One RHS evaluation as CVODES makes it, at the state `prepare` leaves (assembled, in
// equilibrium, ...). Sets the bodies / coords / states / newton_it counters; returns false
// (after SkipWithError) when the preparation or the warm-up evaluation fails.
inline bool benchRhsAt(benchmark::State& state, const camber::Model& m, const Prepare& prepare) {
  camber::Data<double> d(m);
  try {
    prepare(d);
    camber::MultibodyOde ode(d, camber::SolverOptions{});
    std::vector<double> y;
    ode.stateVector(y);
    std::vector<double> ydot(y.size(), 0.0);
    const double t = d.t;
    ode.rhs(t, y.data(), ydot.data());  // warm-up (workspace allocation, caches)
    for (auto _ : state) {
      benchmark::DoNotOptimize(y.data());
      ode.rhs(t, y.data(), ydot.data());
      benchmark::DoNotOptimize(ydot.data());
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["bodies"] = static_cast<double>(m.bodies.size());
    state.counters["coords"] = m.nq();
    state.counters["states"] = static_cast<double>(y.size());
    state.counters["newton_it"] = d.newton_iterations;
    return true;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return false;
  }
}

// The stages of one RHS evaluation separately (where the time goes), on the assembled state.
// Every stage is idempotent there, so it can be repeated on its own.
enum class Stage { PositionKinematics, Constraints, DependentLu, Velocity, Bias, Forces, Dynamics };

inline void benchStage(benchmark::State& state, const camber::Model* m, Stage stage, const Prepare& prepare) {
  camber::Data<double> d(*m);
  try {
    prepare(d);
    camber::MultibodyOde ode(d, camber::SolverOptions{});
    std::vector<double> y, ydot;
    ode.stateVector(y);
    ydot.resize(y.size());
    ode.rhs(d.t, y.data(), ydot.data());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto& rows = d.part.rows;
  const auto& dep = d.part.dep;
  const Eigen::Index nr = static_cast<Eigen::Index>(rows.size());
  camber::MatX<double> Jd(nr, nr);
  for (auto _ : state) {
    switch (stage) {
      case Stage::PositionKinematics: camber::positionKinematics(d); break;
      case Stage::Constraints: camber::evaluateConstraints(d, true); break;
      case Stage::DependentLu:
        // What solvePosition does once per Newton iteration besides the two stages above.
        for (Eigen::Index i = 0; i < nr; ++i)
          for (Eigen::Index j = 0; j < nr; ++j)
            Jd(i, j) = d.phi_z(rows[static_cast<size_t>(i)], dep[static_cast<size_t>(j)]);
        d.lu_dep.compute(Jd);
        break;
      case Stage::Velocity: camber::solveVelocity(d); break;
      case Stage::Bias: camber::biasAccelerations(d); break;
      case Stage::Forces: camber::computeForces(d); break;
      case Stage::Dynamics: camber::solveDynamics(d); break;
    }
    benchmark::DoNotOptimize(d.zdd.data());
    benchmark::ClobberMemory();
  }
}


inline const std::pair<const char*, Stage> kStages[] = {
    {"1-position-kinematics", Stage::PositionKinematics}, {"2-constraints+jacobian", Stage::Constraints},
    {"3-dependent-lu", Stage::DependentLu},               {"4-velocity", Stage::Velocity},
    {"5-bias-accelerations", Stage::Bias},                {"6-forces", Stage::Forces},
    {"7-dynamics", Stage::Dynamics}};

// The mean cost of the RHS calls CVODES makes while it integrates from the state `prepare`
// leaves in a fresh workspace (the integration loop of camber::simulate without outputs):
// counters rhs_calls, newton_avg (position-problem iterations per call), us_per_rhs.
inline void benchRhsIntegrated(benchmark::State& state, const camber::Model& m, const Prepare& prepare,
                               const camber::IntegratorOptions& io, double t0, double t_end) {
  double seconds = 0.0;
  long calls = 0, newton = 0;
  for (auto _ : state) {
    camber::Data<double> d(m);
    try {
      prepare(d);
      camber::MultibodyOde ode(d, camber::SolverOptions{});
      TimedOde timed(ode, d);
      std::vector<double> y, yacc(static_cast<size_t>(ode.size()));
      ode.stateVector(y);
      camber::CvodesIntegrator cv(timed, io);
      cv.init(t0, y.data(), t_end);
      for (double t = t0; t < t_end - 1e-12;) {
        t = cv.step();
        cv.interpolate(t, yacc.data());
        ode.kinematics(t, yacc.data());
        ode.accept();
      }
      seconds += timed.seconds;
      calls += timed.calls;
      newton += timed.newton;
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  state.counters["rhs_calls"] = static_cast<double>(calls) / static_cast<double>(state.iterations());
  state.counters["newton_avg"] = calls ? static_cast<double>(newton) / static_cast<double>(calls) : 0.0;
  state.counters["us_per_rhs"] = calls ? 1e6 * seconds / static_cast<double>(calls) : 0.0;
}

// A full camber::simulate() per iteration, timed; the last result is returned for the caller's
// counters, which always get steps, rhs_evals (engine count, output evaluations included),
// sim_s and x_realtime (simulated seconds per wall second).
inline camber::SimulationResult benchSimulate(benchmark::State& state, const camber::Model& m,
                                              const camber::SimulationOptions& opt) {
  camber::SimulationResult res;
  double wall = 0.0;
  for (auto _ : state) {
    const auto w0 = std::chrono::steady_clock::now();
    try {
      res = camber::simulate(m, opt);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return res;
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    benchmark::DoNotOptimize(res.channels.data());
  }
  const double simulated = opt.t_end - opt.t_start;
  state.counters["steps"] = static_cast<double>(res.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(res.rhs_evaluations);
  state.counters["sim_s"] = simulated;
  state.counters["x_realtime"] = simulated * static_cast<double>(state.iterations()) / wall;
  return res;
}

// The main() of every benchmark program: Google Benchmark's flags, then `registerAll` (which may
// throw: reported with the program's name), then the runs.
inline int benchMain(int argc, char** argv, const char* program, const std::function<void()>& registerAll) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    registerAll();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace camber::bench
