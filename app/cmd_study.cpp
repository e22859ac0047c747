// camber study: Camber's main job on the bundled models. The coach through the step steer and
// the speed bumps with a short summary, then the benchmark mechanisms' validation table.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/options.hpp"
#include "app/commands.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/linearization.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/sensitivity/ranking.hpp"

namespace camber::app {

namespace {

double meanOver(const SimulationResult& r, const std::string& ch, double t0, double t1) {
  const auto& t = r.find("t")->values;
  const auto& v = r.find(ch)->values;
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) { s += v[i]; ++n; }
  return n ? s / n : 0.0;
}

double minTireLoad(const SimulationResult& r, std::string* which) {
  double lo = 1e300;
  for (const Channel& c : r.channels) {
    if (c.name.rfind("tire.", 0) != 0 || c.name.size() < 3 || c.name.substr(c.name.size() - 3) != ".fz") continue;
    for (double v : c.values)
      if (v < lo) { lo = v; *which = c.name; }
  }
  return lo;
}

// Steady straight running of a vehicle model at the maneuver's speed: axle loads (tires grouped
// by wheel-centre x), spring lengths against their reference (loaded) lengths, and the
// linearized modes below `max_hz`.
void printEquilibrium(const Model& m, const Maneuver& man, double max_hz) {
  const SimulationOptions o = maneuverOptions(man);
  Data<double> d(m);
  assemble(d, o.t_start, o.solver);
  EquilibriumOptions eo;
  eo.speed = o.equilibrium_speed;
  const EquilibriumReport rep = solveEquilibrium(d, eo);
  MultibodyOde ode(d, o.solver);
  {
    std::vector<double> y;
    ode.stateVector(y);
    ode.evaluate(o.t_start, y.data());
  }
  std::printf("   steady straight running at %.2f m/s: %d Newton iterations, residual %.1e\n", man.speed, rep.iterations,
              rep.residual);
  // Axles: tires whose wheel centres lie within 0.5 m in x.
  struct Axle {
    double x = 0, fz = 0;
    std::string tires;
  };
  std::vector<Axle> axles;
  double total = 0;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::Tire) continue;
    const double x = d.c[static_cast<size_t>(e.body_a)](0), fz = d.tires[k].fz;
    total += fz;
    auto it = std::find_if(axles.begin(), axles.end(), [&](const Axle& a) { return std::abs(a.x - x) < 0.5; });
    if (it == axles.end()) {
      axles.push_back({x, 0.0, ""});
      it = axles.end() - 1;
    }
    it->fz += fz;
    it->tires += (it->tires.empty() ? "" : ",") + e.name;
  }
  for (const Axle& a : axles)
    std::printf("   axle at x = %6.2f m (%s): %8.0f N = %6.3f t (%.1f %% of the tire loads)\n", a.x, a.tires.c_str(), a.fz,
                a.fz / 9.81 / 1000.0, 100.0 * a.fz / total);
  // Springs: length now and at the reference configuration (all joint coordinates 0).
  Data<double> ref(m);
  positionKinematics(ref);
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::PointSpringDamper || e.stiffness.value == 0.0) continue;
    const ElementState<double> st = elementState(d, k), st0 = elementState(ref, k);
    std::printf("   spring %-14s length %.4f m (reference %.4f m, %+.1f mm), force %8.0f N\n", e.name.c_str(), st.length,
                st0.length, 1000.0 * (st.length - st0.length), st.force);
  }
  const std::vector<LinearMode> modes = linearModes(d, o.solver, o.t_start);
  std::printf("   linearized modes up to %.0f Hz (natural frequency, damping ratio, body with most of the modal\n"
              "   kinetic energy and its share, its main motion in its own axes):\n", max_hz);
  for (const LinearMode& md : modes) {
    if (md.frequency_hz > max_hz) continue;
    if (md.frequency_hz < 1e-3) {  // a free motion (e.g. lateral drift of a rolling vehicle), not a vibration
      std::printf("     rigid-body motion (no stiffness, zero frequency)  %-12s %3.0f %%  %s\n", md.body.c_str(),
                  100.0 * md.body_share, md.motion.c_str());
      continue;
    }
    std::printf("     %7.3f Hz  zeta %5.3f  %-12s %3.0f %%  %s\n", md.frequency_hz, md.damping_ratio, md.body.c_str(),
                100.0 * md.body_share, md.motion.c_str());
  }
}

void coachStudy(const std::string& model_file, const std::string& maneuver_dir, bool sensitivities) {
  const Model coach = loadModel(model_file);
  std::printf("== %s (%s)\n", coach.name.c_str(), model_file.c_str());
  for (const char* mf : {"step-steer.json", "speed-bumps.json"}) {
    const std::string path = (std::filesystem::path(maneuver_dir) / mf).string();
    const Maneuver man = loadManeuver(path);
    const Model m = applyManeuver(coach, man);
    if (man.kind == Maneuver::Kind::StepSteer) {
      std::printf("-- static design\n");
      printEquilibrium(m, man, 20.0);
    }
    SensitivityResult sens;
    if (sensitivities) sens = simulateWithSensitivities(m, maneuverOptions(man), selectParameters(m, {}));
    else sens.simulation = simulate(m, maneuverOptions(man));
    const SimulationResult& r = sens.simulation;
    std::string tire;
    const double fzmin = minTireLoad(r, &tire);
    const std::string with = sensitivities ? " with " + std::to_string(sens.params.size()) + " AD sensitivities" : "";
    std::printf("-- %s: %d DOF, %ld steps, %.2f s wall for %.2f s simulated%s (%.1fx real time), equilibrium in %d Newton iterations\n",
                man.name.c_str(), r.info.dof(), r.stats.steps, r.wall_seconds, man.t_end, with.c_str(),
                man.t_end / r.wall_seconds, r.equilibrium_iterations);
    if (man.kind == Maneuver::Kind::StepSteer) {
      const double ay = meanOver(r, "vehicle.ay", man.t_end - 0.5, man.t_end);
      const double roll = meanOver(r, "vehicle.roll", man.t_end - 0.5, man.t_end);
      const double yr = meanOver(r, "vehicle.yaw_rate", man.t_end - 0.5, man.t_end);
      std::printf("   steady lateral acceleration %.3f m/s² (%.3f g), yaw rate %.4f rad/s, roll %.3f deg, roll gradient %.2f deg/g\n",
                  ay, ay / 9.81, yr, roll * 57.29578, ay != 0 ? roll * 57.29578 / (ay / 9.81) : 0.0);
    } else {
      const auto& az = r.find("vehicle.az")->values;
      double lo = 0, hi = 0;
      for (double v : az) { lo = std::min(lo, v); hi = std::max(hi, v); }
      std::printf("   bodywork vertical acceleration: peak %.3f m/s² (%.3f g), min %.3f m/s² (%.3f g)\n", hi, hi / 9.81, lo, lo / 9.81);
    }
    std::printf("   minimum tire load %.0f N (%s)\n", fzmin, tire.c_str());
    for (const std::string& ev : r.events) std::printf("   event: %s\n", ev.c_str());
    if (!sensitivities) continue;
    const Evaluation ev = evaluateRun(m, man, r, &sens);
    std::printf("   %s objective %.5g %s (%s); grip constraint %.4f, contact constraint %.4f (feasible <= 0)\n",
                ev.objective.name.c_str(), ev.objective.value, ev.objective.unit.c_str(), ev.objective.description.c_str(),
                ev.grip.value, ev.contact.value);
    printRanking("   ranking (paper Table 2): " + std::to_string(sens.params.size()) +
                     " design parameters by maximum absolute position sensitivity, direct differentiation",
                 rankParameters(m, sens), RankingExtras{ev.params, ev.objective.gradient_normalised, ev.objective.name});
  }
}

void benchmarkStudy(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::printf("== benchmark mechanisms (%s)\n", dir.c_str());
  std::printf("%-26s %4s %5s %9s %8s %8s %12s %12s %9s\n", "model", "DOF", "red.", "t_end[s]", "steps",
              "evals", "|dE|max[J]", "residual[m]", "wall[s]");
  for (const auto& f : files) {
    const Model m = loadModel(f.string());
    // The model file's optional "run" block gives its reference run (t_end, dt_out, tolerances).
    SimulationOptions opt;
    opt.t_end = 10.0;
    opt.dt_out = 0.01;
    const nlohmann::json doc = JsonIn::parseFile(f.string());
    if (doc.contains("run")) {
      const auto& r = doc["run"];
      opt.t_end = r.value("study_t_end", r.value("t_end", opt.t_end));
      opt.dt_out = r.value("dt_out", opt.dt_out);
      opt.integrator.rtol = r.value("rtol", opt.integrator.rtol);
      opt.integrator.atol = r.value("atol", opt.integrator.atol);
    }
    SimulationResult res;
    try {
      res = simulate(m, opt);
    } catch (const NumericalError& e) {
      // Name the mechanism: the table stops at the run that failed.
      const std::string what = e.what();
      const size_t colon = what.find(": ");
      throw NumericalError(e.time(), f.string() + ": " + (colon == std::string::npos ? what : what.substr(colon + 2)));
    }
    const auto& E = res.find("energy.total")->values;
    double drift = 0;
    for (double e : E) drift = std::max(drift, std::abs(e - E.front()));
    std::printf("%-26s %4d %5d %9.4g %8ld %8ld %12.3e %12.3e %9.3f\n", f.stem().string().c_str(), res.info.dof(),
                res.info.redundant(), opt.t_end, res.stats.steps, res.rhs_evaluations, drift,
                res.max_position_residual, res.wall_seconds);
  }
}

}  // namespace

void registerEquilibrium(CLI::App& app) {
  auto* cmd = app.add_subcommand("equilibrium", "Steady straight running of a vehicle: axle loads, springs, linearized modes");
  static std::string model, maneuver;
  static double max_hz = 20.0;
  cmd->add_option("MODEL", model, "Vehicle model file (JSON)")->required();
  cmd->add_option("--maneuver", maneuver, "Maneuver whose speed and road apply")->required();
  cmd->add_option("--max-hz", max_hz, "Highest mode frequency listed [Hz]")->capture_default_str()->check(kFinitePositive);
  cmd->callback([] {
    const Maneuver man = loadManeuver(maneuver);
    const Model m = applyManeuver(loadModel(model), man);
    std::printf("%s with %s\n", m.name.c_str(), man.name.c_str());
    printEquilibrium(m, man, max_hz);
  });
}

// A bundled file or folder named relative to the repository (models/...): as given when it exists
// from the current directory, else beside the executable in the build tree (build/app/camber ->
// the repository) or in an installation (PREFIX/bin/camber -> PREFIX/share/camber), so that
// `camber study` runs from any directory.
std::string bundled(const std::string& rel) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (rel.empty() || fs::exists(rel, ec) || fs::path(rel).is_absolute()) return rel;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return rel;
  for (const fs::path& root : {exe.parent_path() / ".." / "..", exe.parent_path() / ".." / "share" / "camber"}) {
    const fs::path cand = root / rel;
    if (fs::exists(cand, ec)) return fs::weakly_canonical(cand, ec).string();
  }
  return rel;
}

void registerStudy(CLI::App& app) {
  auto* cmd = app.add_subcommand("study", "Camber's main job: the coach through both maneuvers, then the benchmark table");
  static std::string coach = "models/coach/coach.json", maneuvers = "models/maneuvers", bench = "models/benchmarks";
  static std::string project = "models/projects/quickstart.json", report = "camber-study-report";
  static bool no_sens = false;
  cmd->add_flag("--no-sensitivities", no_sens, "Skip the sensitivity analysis (ranking tables, objectives)");
  cmd->add_option("--coach", coach, "Vehicle model")->capture_default_str();
  cmd->add_option("--maneuvers", maneuvers, "Folder with step-steer.json and speed-bumps.json")->capture_default_str();
  cmd->add_option("--benchmarks", bench, "Folder with benchmark mechanisms (empty: skip)")->capture_default_str();
  cmd->add_option("--project", project, "Project run last, with its report (empty: skip)")->capture_default_str();
  cmd->add_option("--report", report, "Folder of that project's results and report (started afresh)")->capture_default_str();
  cmd->callback([] {
    coach = bundled(coach);
    maneuvers = bundled(maneuvers);
    bench = bundled(bench);
    project = bundled(project);
    if (!coach.empty()) coachStudy(coach, maneuvers, !no_sens);
    if (!bench.empty()) benchmarkStudy(bench);
    if (!project.empty()) {
      std::printf("\n== Optimisation: %s (camber run; report in %s/) ==\n", project.c_str(), report.c_str());
      std::fflush(stdout);
      // The demo starts afresh: an earlier journal of this folder is removed (its results and
      // report are replaced atomically at the end).
      std::error_code ec;
      std::filesystem::remove(report + "/journal.jsonl", ec);
      runBatch(project, report, 0, false, false);
    }
  });
}

}  // namespace camber::app
