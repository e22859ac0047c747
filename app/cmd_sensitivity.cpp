// camber sensitivity MODEL.json --maneuver M.json [--params all|NAME,...] --out DIR
// State sensitivities by direct differentiation (ADOL-C + CVODES), their time histories and the
// paper's Table 2 ranking.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/io/results.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/sensitivity/ranking.hpp"

namespace camber::app {

namespace {

// "N/m" -> "m/(N/m)": the unit of d(channel)/d(parameter).
std::string ratioUnit(const std::string& num, const std::string& den) {
  if (den.empty() || den == "-") return num;
  return num + "/(" + den + ")";
}

}  // namespace

void printRanking(const std::string& title, const std::vector<RankEntry>& rank) {
  std::printf("%s\n", title.c_str());
  std::printf("  %-4s %-10s %14s %16s  %-28s %8s %12s  %s\n", "rank", "parameter", "max|dq/db~|", "dq/db", "coordinate",
              "t [s]", "rel. b/q dq/db", "(unit of dq/db)");
  int i = 1;
  for (const RankEntry& e : rank)
    std::printf("  %-4d %-10s %14.6g %16.6g  %-28s %8.3f %12.4g  (m or rad per %s)\n", i++, e.name.c_str(), e.normalised,
                e.raw, e.coordinate.c_str(), e.time, e.relative, e.unit.c_str());
}

void registerSensitivity(CLI::App& app) {
  auto* cmd = app.add_subcommand("sensitivity",
                                 "State sensitivities by direct differentiation (ADOL-C, CVODES) with the parameter ranking");
  static std::string file, maneuver, params = "design", out;
  static std::vector<std::string> sets;
  static double rtol = 0, atol = 0;
  static bool no_errcon = false;
  static std::string method = "implicit";
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--maneuver", maneuver, "Maneuver file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--params", params, "design (every parameter not marked \"design\": false), all, or a comma-separated list of names")->capture_default_str();
  cmd->add_option("--out", out, "Output folder: created, or replaced as a whole when it holds only an earlier sensitivity output (complete or unchanged)")->required();
  cmd->add_option("--rtol", rtol, "Relative tolerance (default: the maneuver's)")->check(kFinitePositive);
  cmd->add_option("--atol", atol, "Absolute tolerance (default: the maneuver's)")->check(kFinitePositive);
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->add_flag("--no-sensitivity-error-control", no_errcon,
                "Leave the sensitivities out of the integrator's error test (faster, accuracy not checked)");
  cmd->add_option("--method", method,
                  "How ADOL-C differentiates the right-hand side: implicit (traceless, dynamics by the implicit "
                  "function theorem; fastest), full-ad (traceless through everything) or tape (taped, replayed by "
                  "fov_forward, retaped when a branch changes); the last two are for cross-checks")
      ->check(CLI::IsMember({"implicit", "full-ad", "tape"}))
      ->capture_default_str();
  cmd->callback([] {
    const Maneuver man = loadManeuver(maneuver);
    const Model m = applyManeuver(loadModel(file, parseSets(sets)), man);
    SimulationOptions opt = maneuverOptions(man);
    if (rtol > 0) opt.integrator.rtol = rtol;
    if (atol > 0) opt.integrator.atol = atol;
    opt.integrator.sensitivity_error_control = !no_errcon;
    const std::vector<int> sel = selectParameters(m, splitCommaList(params));
    namespace fs = std::filesystem;
    // The folder is replaced as a whole at the end (complete or unchanged): refuse one that holds
    // anything this command did not write, before the run.
    std::error_code ec;
    if (fs::exists(fs::symlink_status(out, ec))) {
      if (!fs::is_directory(fs::symlink_status(out, ec)))
        throw InputError(out, "--out", "exists and is not a folder: give a new or empty folder");
      for (const auto& f : fs::directory_iterator(out, ec)) {
        const std::string n = f.path().filename().string();
        const bool ours = n == "states.csv" || n == "ranking.json" ||
                          (n.rfind("d_", 0) == 0 && n.size() > 6 && n.substr(n.size() - 4) == ".csv");
        if (!ours || !f.is_regular_file())
          throw InputError(out, "--out", "the folder holds \"" + escapeForMessage(n) +
                                             "\", which this command did not write; results replace the folder as a "
                                             "whole: give a new or empty folder");
      }
    }
    const SensitivityMethod how = method == "tape"      ? SensitivityMethod::Tape
                                  : method == "full-ad" ? SensitivityMethod::FullAD
                                                        : SensitivityMethod::ImplicitDynamics;
    const SensitivityResult r = simulateWithSensitivities(m, opt, sel, how);
    const std::vector<RankEntry> rank = rankParameters(m, r);
    writeDirectoryAtomically(out, [&](const std::string& dir) {
      // States (as camber simulate writes them).
      writeResultsCsv((fs::path(dir) / "states.csv").string(), r.simulation);
      // One CSV per parameter: t, then d<channel>/d<parameter>.
      const auto& t = r.simulation.find("t")->values;
      for (size_t j = 0; j < sel.size(); ++j) {
        const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
        writeFileAtomically((fs::path(dir) / ("d_" + p.name + ".csv")).string(), [&](std::ostream& os) {
          os << "t";
          for (size_t c = 0; c < r.names.size(); ++c) os << ",d" << r.names[c] << "/d" << p.name;
          os << "\n";
          std::string row;
          for (size_t k = 0; k < t.size(); ++k) {
            row.clear();
            appendCsvNumber(row, t[k], 10);
            for (size_t c = 0; c < r.names.size(); ++c) {
              row += ',';
              appendCsvNumber(row, r.values[j][c][k], 10);
            }
            row += '\n';
            os.write(row.data(), static_cast<std::streamsize>(row.size()));
          }
        });
      }
      // Units of every column, and the ranking.
      nlohmann::json units = nlohmann::json::object(), table = nlohmann::json::array();
      for (size_t j = 0; j < sel.size(); ++j) {
        const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
        for (size_t c = 0; c < r.names.size(); ++c)
          units["d" + r.names[c] + "/d" + p.name] = ratioUnit(r.units[c], p.unit);
      }
      int i = 1;
      for (const RankEntry& e : rank) {
        const Parameter& p = m.parameters[static_cast<size_t>(e.param)];
        table.push_back({{"rank", i++},
                         {"parameter", e.name},
                         {"unit", e.unit},
                         {"value", p.value},
                         {"lower", p.lower},
                         {"upper", p.upper},
                         {"max_abs_normalised_sensitivity", e.normalised},
                         {"normalised_unit", "m or rad (per unit of the normalised parameter, eq. 14)"},
                         {"raw_sensitivity", e.raw},
                         {"coordinate", e.coordinate},
                         {"time_s", e.time},
                         {"max_abs_relative_sensitivity", e.relative},
                         {"relative_coordinate", e.relative_coordinate}});
      }
      const nlohmann::json doc = {{"model", m.name},
                                  {"maneuver", man.name},
                                  {"integrator", {{"rtol", opt.integrator.rtol}, {"atol", opt.integrator.atol},
                                                  {"sensitivity_error_control", opt.integrator.sensitivity_error_control},
                                                  {"method", method}}},
                                  {"steps", r.simulation.stats.steps},
                                  {"sensitivity_rhs_evaluations", r.simulation.stats.sens_rhs_evals},
                                  {"wall_seconds", r.simulation.wall_seconds},
                                  {"ranking", table},
                                  {"units", units}};
      writeFileAtomically((fs::path(dir) / "ranking.json").string(), [&](std::ostream& os) { os << doc.dump(1) << "\n"; });
    });
    printRanking(m.name + ", " + man.name + ": parameters by maximum absolute position sensitivity", rank);
    const IntegratorStats& st = r.simulation.stats;
    std::printf("integrator: %ld steps (error-test failures: %ld on the states, %ld on the sensitivities, counted apart), %ld Newton "
                "iterations, %ld right-hand sides, %ld Jacobians (%s), %ld sensitivity right-hand sides (all %zu "
                "directions each), %ld sensitivity corrector iterations\n",
                st.steps, st.error_test_fails, st.sens_error_test_fails, st.newton_iters, st.rhs_evals, st.jac_evals,
                st.exact_jacobian ? "ADOL-C" : "difference quotients",
                st.sens_rhs_evals, sel.size(), st.sens_newton_iters);
    if (how == SensitivityMethod::Tape)
      std::printf("ADOL-C tapes: %ld recorded, %ld sensitivity right-hand sides from replays, %ld replays rejected "
                  "(a changed branch)\n",
                  r.tapes, r.tape_replays, r.tape_rejections);
    std::printf("%zu parameters, %ld steps, %.2f s wall; wrote %s/{states.csv, d_<parameter>.csv, ranking.json}\n",
                sel.size(), st.steps, r.simulation.wall_seconds, out.c_str());
  });
}

}  // namespace camber::app
