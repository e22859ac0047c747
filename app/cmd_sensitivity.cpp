// camber sensitivity MODEL.json --maneuver M.json [--params all|NAME,...] --out DIR
//   [--rank-by coordinates|objective|CHANNELS] [--measure raw|change] [--channels P] [--every N]
// State sensitivities by direct differentiation (ADOL-C + CVODES), their time histories and the
// parameter ranking: the paper's Table 2 (coordinates) or by chosen channels or the objective,
// with the maneuver's normalised objective gradient beside it.
#include <cmath>
#include <cstdio>
#include <limits>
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
#include "engine/optimization/objectives.hpp"
#include "engine/sensitivity/ranking.hpp"

namespace camber::app {

namespace {

// "N/m" -> "m/(N/m)": the unit of d(channel)/d(parameter).
std::string ratioUnit(const std::string& num, const std::string& den) {
  if (den.empty() || den == "-") return num;
  return num + "/(" + den + ")";
}

}  // namespace

void printRanking(const std::string& title, const std::vector<RankEntry>& rank, const RankingExtras& extra) {
  std::printf("%s\n", title.c_str());
  const bool grad = !extra.objective_gradient.empty();
  std::printf("  %-4s %-10s %14s %16s  %-30s %8s %10s", "rank", "parameter", "max|dy/db~|", "dy/db", "channel", "t [s]",
              "b/|y| dy/db");
  if (grad) std::printf(" %14s", ("d" + extra.objective_name + "/db~").c_str());
  std::printf("  %s\n", "(unit of dy/db)");
  int i = 1;
  for (const RankEntry& e : rank) {
    char rel[32];
    if (std::isfinite(e.relative)) std::snprintf(rel, sizeof rel, "%10.4g", e.relative);
    else std::snprintf(rel, sizeof rel, "%10s", "-");
    std::printf("  %-4d %-10s %14.6g %16.6g  %-30s %8.3f %s", i++, e.name.c_str(), e.normalised, e.raw,
                e.coordinate.c_str(), e.time, rel);
    if (grad) {
      double g = std::numeric_limits<double>::quiet_NaN();
      for (size_t k = 0; k < extra.params.size(); ++k)
        if (extra.params[k] == e.param) g = extra.objective_gradient[k];
      std::printf(" %14.6g", g);
    }
    std::printf("  (%s per %s)\n", e.channel_unit.c_str(), e.unit.c_str());
  }
}

static RankOptions parseRankBy(const std::string& rank_by, const std::string& measure, double noise_floor) {
  RankOptions o;
  if (rank_by != "coordinates" && rank_by != "objective") o.channels = splitCommaList(rank_by);
  if (measure != "raw" && measure != "change")
    throw InputError("", "--measure " + measure, "expected raw or change");
  o.measure = measure == "change" ? RankMeasure::Change : RankMeasure::Raw;
  o.noise_floor = noise_floor;
  return o;
}

void registerSensitivity(CLI::App& app) {
  auto* cmd = app.add_subcommand("sensitivity",
                                 "State sensitivities by direct differentiation (ADOL-C, CVODES) with the parameter ranking");
  static std::string file, maneuver, params = "design", out, rank_by = "coordinates", measure = "raw", channels;
  static std::vector<std::string> sets;
  static double rtol = 0, atol = 0;
  static int every = 1;
  static bool no_errcon = false;
  static std::string method = "implicit";
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--maneuver", maneuver, "Maneuver file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--params", params, "Comma-separated: design (every parameter not marked \"design\": false), all, names, or patterns with '*' (hp_*: the coach's front hardpoints)")->capture_default_str();
  cmd->add_option("--out", out, "Output folder: created, or replaced as a whole when it holds only an earlier sensitivity output (complete or unchanged)")->required();
  cmd->add_option("--rank-by", rank_by,
                  "What the ranking ranks on: coordinates (every joint coordinate, the paper's Table 2), objective (the "
                  "maneuver's objective gradient), or a comma-separated list of channels or patterns with '*' "
                  "(vehicle.cg.ay, point.driver_seat.az, tire.*.fz, force.*.force)")
      ->capture_default_str();
  cmd->add_option("--measure", measure,
                  "raw: max over time of |dy/db~|; change: of |d(y(t) - y(0))/db~| (the response without the static "
                  "offset a parameter gives at t = 0)")
      ->check(CLI::IsMember({"raw", "change"}))
      ->capture_default_str();
  cmd->add_option("--channels", channels,
                  "Channels written to the d_<parameter>.csv files: comma-separated names or patterns with '*' "
                  "(default: all)");
  cmd->add_option("--every", every, "Write every N-th output sample to the files (and the last one)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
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
    if (rank_by == "objective" && man.objective().empty())
      throw InputError(maneuver, "/type",
                       "--rank-by objective: this maneuver has no objective (a straight run without a \"comfort\" "
                       "block); rank by coordinates or by channels");
    // Noise floor of the relative column: 100 times the integrator's absolute tolerance.
    const RankOptions ro = parseRankBy(rank_by, measure, 100.0 * opt.integrator.atol);
    const std::vector<std::string> file_patterns = splitCommaList(channels);
    namespace fs = std::filesystem;
    // The folder is replaced as a whole at the end (complete or unchanged): refuse one that holds
    // anything this command did not write, before the run.
    std::error_code ec;
    if (fs::exists(fs::symlink_status(out, ec))) {
      if (!fs::is_directory(fs::symlink_status(out, ec)))
        throw InputError(out, "--out", "exists and is not a folder: give a new or empty folder");
      auto ends = [](const std::string& n, const std::string& e) {
        return n.size() > e.size() && n.compare(n.size() - e.size(), e.size(), e) == 0;
      };
      for (const auto& f : fs::directory_iterator(out, ec)) {
        const std::string n = f.path().filename().string();
        const bool ours = n == "states.csv" || n == "states.units.json" || n == "ranking.json" ||
                          (n.rfind("d_", 0) == 0 && (ends(n, ".csv") || ends(n, ".units.json")));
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
    // The channels of the files, checked before anything is written.
    std::string unmatched;
    const std::vector<size_t> cols = matchingChannels(file_patterns.empty() ? std::vector<std::string>{"*"} : file_patterns,
                                                      r.names, unmatched);
    if (!unmatched.empty()) throw InputError("", "--channels " + unmatched, "matches no sensitivity channel of this run");
    // The objective and its normalised gradient, beside every ranking.
    RankingExtras extra;
    Evaluation ev;
    const bool has_objective = !man.objective().empty();
    if (has_objective) {
      ev = evaluateRun(m, man, r.simulation, &r);
      extra.params = ev.params;
      extra.objective_gradient = ev.objective.gradient_normalised;
      extra.objective_name = ev.objective.name;
    }
    std::vector<RankEntry> rank;
    if (rank_by == "objective") {
      // Ranked on |dψ/db~|; the largest normalised coordinate sensitivity stays beside it.
      RankOptions coords = ro;
      coords.channels.clear();
      rank = rankParameters(m, r, coords);
      auto grad = [&](const RankEntry& e) {
        for (size_t k = 0; k < ev.params.size(); ++k)
          if (ev.params[k] == e.param) return std::abs(ev.objective.gradient_normalised[k]);
        return 0.0;
      };
      std::stable_sort(rank.begin(), rank.end(), [&](const RankEntry& a, const RankEntry& b) { return grad(a) > grad(b); });
    } else {
      rank = rankParameters(m, r, ro);
    }
    const auto& t = r.simulation.find("t")->values;
    std::vector<size_t> rows;
    for (size_t k = 0; k < t.size(); ++k)
      if (k % static_cast<size_t>(every) == 0 || k + 1 == t.size()) rows.push_back(k);
    writeDirectoryAtomically(out, [&](const std::string& dir) {
      // States (as camber simulate writes them, at the same samples as the sensitivity files).
      SimulationResult states = r.simulation;
      if (every > 1)
        for (Channel& ch : states.channels) {
          std::vector<double> v;
          for (size_t k : rows) v.push_back(ch.values[k]);
          ch.values = std::move(v);
        }
      writeResults((fs::path(dir) / "states.csv").string(), m, states);
      // One CSV per parameter: t, then d<channel>/d<parameter>, with its units beside it.
      for (size_t j = 0; j < sel.size(); ++j) {
        const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
        const std::string path = (fs::path(dir) / ("d_" + p.name + ".csv")).string();
        std::vector<std::string> names{"t"}, units{"s"};
        for (size_t c : cols) {
          names.push_back("d" + r.names[c] + "/d" + p.name);
          units.push_back(ratioUnit(r.units[c], p.unit));
        }
        writeFileAtomically(path, [&](std::ostream& os) {
          for (size_t c = 0; c < names.size(); ++c) os << (c ? "," : "") << names[c];
          os << "\n";
          CsvRow row;
          char* const begin = row.reserve(1 + cols.size());
          const auto& values = r.values[j];
          for (size_t k : rows) {
            char* o = writeCsvNumber(begin, t[k], 10);
            for (size_t c : cols) {
              *o++ = ',';
              o = writeCsvNumber(o, values[c][k], 10);
            }
            *o++ = '\n';
            os.write(begin, o - begin);
          }
        });
        writeUnitsSidecar(path, names, units);
      }
      // Units of every column, and the ranking.
      nlohmann::json units = nlohmann::json::object(), table = nlohmann::json::array();
      for (size_t j = 0; j < sel.size(); ++j) {
        const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
        for (size_t c : cols) units["d" + r.names[c] + "/d" + p.name] = ratioUnit(r.units[c], p.unit);
      }
      int i = 1;
      for (const RankEntry& e : rank) {
        const Parameter& p = m.parameters[static_cast<size_t>(e.param)];
        nlohmann::json row = {{"rank", i++},
                              {"parameter", e.name},
                              {"unit", e.unit},
                              {"value", p.value},
                              {"lower", p.lower},
                              {"upper", p.upper},
                              {"max_abs_normalised_sensitivity", e.normalised},
                              {"normalised_unit", e.channel_unit + " (per unit of the normalised parameter, eq. 14)"},
                              {"raw_sensitivity", e.raw},
                              {"raw_unit", ratioUnit(e.channel_unit, e.unit)},
                              {"channel", e.coordinate},
                              {"time_s", e.time},
                              {"relative_sensitivity", std::isfinite(e.relative) ? nlohmann::json(e.relative) : nlohmann::json()}};
        for (size_t k = 0; k < extra.params.size(); ++k)
          if (extra.params[k] == e.param) {
            row["objective_gradient_normalised"] = extra.objective_gradient[k];
            row["objective_gradient"] = ev.objective.gradient[k];
          }
        table.push_back(row);
      }
      nlohmann::json doc = {{"model", m.name},
                            {"maneuver", man.name},
                            {"integrator", {{"rtol", opt.integrator.rtol}, {"atol", opt.integrator.atol},
                                            {"sensitivity_error_control", opt.integrator.sensitivity_error_control},
                                            {"method", method}}},
                            {"rank_by", rank_by},
                            {"measure", measure},
                            {"relative_sensitivity_definition",
                             "(b / s) |dy/db| at the ranked channel and time, s = max over the run of |y| (measure raw) "
                             "or |y(t) - y(0)| (change); null where s <= 100 atol"},
                            {"every", every},
                            {"steps", r.simulation.stats.steps},
                            {"sensitivity_rhs_evaluations", r.simulation.stats.sens_rhs_evals},
                            {"wall_seconds", r.simulation.wall_seconds},
                            {"ranking", table},
                            {"units", units}};
      if (has_objective)
        doc["objective"] = {{"name", ev.objective.name}, {"value", ev.objective.value}, {"unit", ev.objective.unit},
                            {"description", ev.objective.description}};
      writeFileAtomically((fs::path(dir) / "ranking.json").string(), [&](std::ostream& os) { os << doc.dump(1) << "\n"; });
    });
    const std::string what = rank_by == "objective"     ? "the objective's normalised gradient |d" + ev.objective.name + "/db~|"
                             : rank_by == "coordinates" ? std::string("maximum absolute position sensitivity")
                                                        : "maximum absolute sensitivity of " + rank_by;
    if (has_objective)
      std::printf("objective %s = %.6g %s (%s)\n", ev.objective.name.c_str(), ev.objective.value, ev.objective.unit.c_str(),
                  ev.objective.description.c_str());
    printRanking(m.name + ", " + man.name + ": parameters by " + what +
                     (ro.measure == RankMeasure::Change ? ", change from t = 0" : ""),
                 rank, extra);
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
    std::printf("%zu parameters, %ld steps, %.2f s wall; wrote %s/{states.csv, d_<parameter>.csv (%zu channels, %zu "
                "samples), their .units.json, ranking.json}\n",
                sel.size(), st.steps, r.simulation.wall_seconds, out.c_str(), cols.size(), rows.size());
  });
}

}  // namespace camber::app
