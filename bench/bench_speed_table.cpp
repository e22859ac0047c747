// Issue 11's speed table in one run: for each coach maneuver, the plain run (in-process and the
// whole `camber simulate` process, as multiples of real time), the cost of one right-hand side
// and of the Jacobian the plain run builds (MultibodyOde::jacobian, structured difference
// quotients) beside one plain difference-quotient Jacobian (a full RHS per state), the direct
// sensitivities for 2 and 19 parameters and forward finite differences of 19 parameters, as
// multiples of the plain run. Every time is CPU time, the best of `--repeat` runs (wall times
// scatter by 30 % on these shared machines; the ratios are taken within one run of this program).
//
// The adjoint column of issue 11 (target 2) has no entry: Camber has no adjoint method yet
// (docs/sensitivity.md, "Speed").
//
// Run: ./build/bench/bench_speed_table [--repeat N] [--maneuver step-steer|speed-bumps] [--no-process]
// Prints a Markdown table on stdout.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

namespace {

const std::vector<std::string> kTable1 = {"k_f",   "l0_f",  "c1_f",  "c2_f",     "c3_f",     "c4_f",     "v11_f",
                                          "v22_f", "k_r",   "l0_r",  "c1_r",     "c2_r",     "c3_r",     "c4_r",
                                          "v11_r", "v22_r", "k_stab_f", "k_stab_r", "k_torsion"};

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Best CPU time of `repeat` calls of f.
double best(int repeat, const std::function<void()>& f) {
  double b = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = cpuSeconds();
    f();
    b = std::min(b, cpuSeconds() - c0);
  }
  return b;
}

struct Row {
  std::string maneuver;
  double t_sim = 0;
  long steps = 0, dd_steps = 0;
  double plain = 0, process = -1, rhs_us = 0, dq_us = 0, jac_us = 0, dd2 = 0, dd19 = 0, fd20 = 0;
  int states = 0;
};

Row measure(const std::string& root, const std::string& stem, int repeat, bool process) {
  const camber::Model coach = camber::loadModel(root + "/models/coach/coach.json");
  const camber::Maneuver man = camber::loadManeuver(root + "/models/maneuvers/" + stem + ".json");
  const camber::Model model = camber::applyManeuver(coach, man);
  const camber::SimulationOptions opt = camber::maneuverOptions(man);
  const std::vector<int> p19 = camber::selectParameters(model, kTable1);
  const std::vector<int> p2 = camber::selectParameters(model, {"l0_f", "c2_r"});
  Row r;
  r.maneuver = stem;
  r.t_sim = opt.t_end - opt.t_start;

  r.plain = best(repeat, [&] { r.steps = camber::simulate(model, opt).stats.steps; });

  // One RHS and one difference-quotient Jacobian (n RHS at states perturbed one component at a
  // time, as CVODES makes it) at the start state: steady straight running.
  {
    camber::Data<double> d(model);
    camber::assemble(d, opt.t_start, opt.solver);
    camber::EquilibriumOptions eo;
    eo.speed = opt.equilibrium_speed;
    camber::solveEquilibrium(d, eo);
    camber::MultibodyOde ode(d, opt.solver);
    std::vector<double> y, ydot;
    ode.stateVector(y);
    ydot.resize(y.size());
    r.states = static_cast<int>(y.size());
    const double t = d.t;
    ode.rhs(t, y.data(), ydot.data());
    const int n_rhs = 2000;
    r.rhs_us = 1e6 / n_rhs * best(repeat, [&] {
      for (int i = 0; i < n_rhs; ++i) ode.rhs(t, y.data(), ydot.data());
    });
    const int n_jac = 50;
    r.dq_us = 1e6 / n_jac * best(repeat, [&] {
      for (int i = 0; i < n_jac; ++i)
        for (size_t j = 0; j < y.size(); ++j) {
          const double yj = y[j];
          y[j] += 1e-8 * std::max(1.0, std::abs(yj));
          ode.rhs(t, y.data(), ydot.data());
          y[j] = yj;
        }
    });
    // The structured Jacobian the plain run uses (MultibodyOde::jacobian), with the error
    // weights of the run's tolerances.
    std::vector<double> ewt(y.size()), jac(y.size() * y.size());
    for (size_t i = 0; i < y.size(); ++i) ewt[i] = 1.0 / (opt.integrator.rtol * std::abs(y[i]) + opt.integrator.atol);
    ode.rhs(t, y.data(), ydot.data());
    camber::OdeSystem::JacobianContext ctx;
    ctx.fy = ydot.data();
    ctx.ewt = ewt.data();
    ctx.h = 1e-3;
    r.jac_us = 1e6 / n_jac * best(repeat, [&] {
      for (int i = 0; i < n_jac; ++i) ode.jacobian(t, y.data(), jac.data(), ctx);
    });
  }

  r.dd2 = best(repeat, [&] { camber::simulateWithSensitivities(model, opt, p2); }) / r.plain;
  r.dd19 = best(repeat, [&] { r.dd_steps = camber::simulateWithSensitivities(model, opt, p19).simulation.stats.steps; }) / r.plain;
  r.fd20 = best(1, [&] {
             camber::simulate(model, opt);
             for (int p : p19) {
               camber::Model m = model;
               const double b = m.parameters[static_cast<size_t>(p)].value;
               m.setParameter(p, b + 1e-6 * (b != 0 ? std::abs(b) : 1.0));
               camber::simulate(m, opt);
             }
           }) / r.plain;

  if (process) {
    const std::filesystem::path out =
        std::filesystem::temp_directory_path() / ("camber-speed-table-" + std::to_string(getpid()) + ".csv");
    const std::vector<std::string> args = {CAMBER_EXECUTABLE, "simulate", root + "/models/coach/coach.json", "--maneuver",
                                           root + "/models/maneuvers/" + stem + ".json", "--out", out.string()};
    r.process = 1e300;
    for (int i = 0; i < repeat; ++i) r.process = std::min(r.process, camber::bench::processCpuSeconds(args));
    std::error_code ec;
    std::filesystem::remove(out, ec);
    std::filesystem::remove(out.string().substr(0, out.string().size() - 4) + ".units.json", ec);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool process = true;
  std::vector<std::string> maneuvers = {"step-steer", "speed-bumps"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--maneuver" && i + 1 < argc) {
      maneuvers = {argv[++i]};
    } else if (a == "--no-process") {
      process = false;
    } else {
      std::fprintf(stderr, "usage: %s [--repeat N] [--maneuver step-steer|speed-bumps] [--no-process]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Row> rows;
  try {
    for (const std::string& m : maneuvers) rows.push_back(measure(CAMBER_SOURCE_DIR, m, repeat, process));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_speed_table: %s\n", e.what());
    return 1;
  }
  std::printf("CPU time, best of %d (forward differences: one run)\n\n", repeat);
  std::printf("| maneuver | plain run [s] (× real time, steps) | `camber simulate` process [s] (× real time) | RHS [µs] | Jacobian [µs] (in RHS; states) | plain DQ Jacobian [µs] (in RHS) "
              "| DDM 2 params (× plain) | DDM 19 params (× plain, steps) | adjoint (× plain) | forward differences 19 params (× plain) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    char proc[64] = "not measured";
    if (r.process > 0) std::snprintf(proc, sizeof proc, "%.3f (%.0f×)", r.process, r.t_sim / r.process);
    std::printf("| %s (%.0f s) | %.3f (%.0f×, %ld) | %s | %.1f | %.0f (%.1f; %d) | %.0f (%.1f) | %.2f | %.1f (%ld) | not implemented | %.1f |\n",
                r.maneuver.c_str(), r.t_sim, r.plain, r.t_sim / r.plain, r.steps, proc, r.rhs_us, r.jac_us, r.jac_us / r.rhs_us,
                r.states, r.dq_us, r.dq_us / r.rhs_us, r.dd2, r.dd19, r.dd_steps, r.fd20);
  }
  return 0;
}
