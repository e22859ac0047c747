// camber simulate MODEL.json --t-end T --dt-out H --out FILE.csv|.json
#include <cstdio>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/io/results.hpp"
#include "engine/maneuvers/maneuver.hpp"

namespace camber::app {

void registerSimulate(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Forward dynamics of a model; writes channels to CSV or JSON");
  static std::string file, out, maneuver;
  static std::vector<std::string> sets;
  static SimulationOptions opt;
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--maneuver", maneuver, "Maneuver file (JSON): road, steering, speed, times")->check(CLI::ExistingFile);
  static double t_end = 0, dt_out = 0;
  cmd->add_option("--t-end", t_end, "End time [s] (required without --maneuver)")->check(kFinitePositive);
  cmd->add_option("--dt-out", dt_out, "Output interval [s] (required without --maneuver)")->check(kFinitePositive);
  cmd->add_option("--rtol", opt.integrator.rtol, "Relative tolerance of the integrator")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--atol", opt.integrator.atol, "Absolute tolerance of the integrator")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--max-step", opt.integrator.max_step, "Largest integrator step [s] (0: no limit)")->capture_default_str()->check(kFiniteNonNegative);
  cmd->add_option("--out", out, "Result file (.csv or .json)")->required();
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->callback([cmd] {
    Model m = loadModel(file, parseSets(sets));
    if (!maneuver.empty()) {
      const Maneuver man = loadManeuver(maneuver);
      m = applyManeuver(m, man);
      const SimulationOptions mo = maneuverOptions(man);
      opt.t_end = mo.t_end;
      opt.dt_out = mo.dt_out;
      opt.start_in_equilibrium = true;
      opt.equilibrium_speed = mo.equilibrium_speed;
      // The maneuver's integrator settings unless the command line gives its own.
      if (cmd->count("--rtol") == 0) opt.integrator.rtol = mo.integrator.rtol;
      if (cmd->count("--atol") == 0) opt.integrator.atol = mo.integrator.atol;
      if (cmd->count("--max-step") == 0) opt.integrator.max_step = mo.integrator.max_step;
    } else if (t_end <= 0 || dt_out <= 0) {
      throw InputError("", "--t-end/--dt-out", "give --t-end and --dt-out [s], or a --maneuver");
    }
    if (t_end > 0) opt.t_end = t_end;
    if (dt_out > 0) opt.dt_out = dt_out;
    if (out.size() < 5 || (out.substr(out.size() - 4) != ".csv" && out.substr(out.size() - 5) != ".json"))
      throw InputError(out, "--out", "output file must end in .csv or .json");
    const SimulationResult r = simulate(m, opt);
    for (const std::string& n : r.info.notes) std::fprintf(stderr, "camber: note: %s\n", n.c_str());
    writeResults(out, m, r);
    const Channel* E = r.find("energy.total");
    double e0 = E->values.front(), drift = 0;
    for (double e : E->values) drift = std::max(drift, std::abs(e - e0));
    std::printf("%s: %d DOF, t = 0 .. %g s, %ld steps, %ld evaluations, %.3f s wall\n", m.name.c_str(), r.info.dof(),
                opt.t_end, r.stats.steps, r.rhs_evaluations, r.wall_seconds);
    if (!m.rows.empty())
      std::printf("coordinate partition: %ld repartitions; %ld singular-position passes (augmented Lagrangian "
                  "formulation for %.3g s of the run)\n",
                  r.repartitions, r.singular_passes, r.singular_seconds);
    std::printf("max closure residual %.3g m, total energy %.6g J (max change %.3g J: conserved only without drivers, "
                "dampers, tires, controllers and applied loads)\n",
                r.max_position_residual, e0, drift);
    for (const std::string& ev : r.events) std::printf("event: %s\n", ev.c_str());
    std::printf("wrote %s (%zu channels x %zu samples%s)\n", out.c_str(), r.channels.size(), r.channels[0].values.size(),
                out.size() > 4 && out.substr(out.size() - 4) == ".csv" ? "; units in the .units.json beside it" : "");
  });
}

}  // namespace camber::app
