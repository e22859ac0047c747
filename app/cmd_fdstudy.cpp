// camber fd-study MODEL.json --maneuver M.json --params NAME[,NAME...] --channel q.chassis.z
//                 [--steps 1e-1,1e-2,...] [--t-end T] [--rtol R] [--atol A]
//                 [--ad-rtol R --ad-atol A] --out FILE.csv
// Finite-difference step study against direct differentiation (the paper's argument that the
// error of numerical differentiation is "noticeable and difficult to control"). For each
// parameter b: one sensitivity run by direct differentiation (ADOL-C + CVODES, the reference),
// and for each relative step h_rel (h = h_rel |b|, or h_rel when b = 0) a forward difference
// (one extra run at b + h) and a central difference (runs at b ± h). Reported per (parameter,
// step, scheme, channel): max_t |FD - AD| / max_t |AD| and the wall time of the scheme's runs.
// CSV columns: parameter,rel_step,scheme,rel_error,max_abs_ad,channel,maneuver,wall_seconds
// (maneuver: the maneuver file's stem, so that studies of several maneuvers can be concatenated;
// rel_error is nan where a perturbed run failed, inf where the AD sensitivity is zero throughout).
// The step actually taken is the representable (b + h) - b (and ((b + h) - (b - h)) / 2).
// The reference may be integrated at tighter tolerances than the finite-difference runs
// (--ad-rtol/--ad-atol), so that its own integration error does not enter the comparison.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

namespace camber::app {

namespace {

std::vector<double> parseSteps(const std::string& s) {
  std::vector<double> out;
  for (const std::string& item : splitCommaList(s)) {
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError("", "--steps " + item, "not a number");
    }
    if (!(v > 0) || !(v < 1) || !std::isfinite(v))
      throw InputError("", "--steps " + item, "a relative step must lie in (0, 1)");
    out.push_back(v);
  }
  if (out.empty()) throw InputError("", "--steps", "no steps given");
  return out;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// One plain run of the maneuver with parameter `name` set to `value` (nullopt: the model's own).
struct Run {
  SimulationResult r;
  std::string error;  // non-empty: the run failed (NumericalError), r is empty
};

Run perturbedRun(const std::string& file, const Maneuver& man, const SimulationOptions& opt,
                 const std::map<std::string, double>& sets, const std::string& name, std::optional<double> value) {
  std::map<std::string, double> o = sets;
  if (value) o[name] = *value;
  const Model m = applyManeuver(loadModel(file, o), man);
  Run run;
  try {
    run.r = simulate(m, opt);
  } catch (const NumericalError& e) {
    run.error = e.what();
  }
  return run;
}

const std::vector<double>& channelValues(const SimulationResult& r, const std::string& ch, const std::string& file) {
  const Channel* c = r.find(ch);
  if (!c) throw InputError(file, "--channel " + ch, "the simulation has no channel \"" + ch + "\"");
  return c->values;
}

// max_t |fd - ad|, with fd = (plus - minus) / h.
double maxAbsError(const std::vector<double>& plus, const std::vector<double>& minus, double h,
                   const std::vector<double>& ad) {
  if (plus.size() != ad.size() || minus.size() != ad.size())
    throw NumericalError(0.0, "finite-difference runs recorded " + std::to_string(plus.size()) + "/" +
                                  std::to_string(minus.size()) + " samples, the reference " +
                                  std::to_string(ad.size()));
  double e = 0;
  for (size_t k = 0; k < ad.size(); ++k) e = std::max(e, std::abs((plus[k] - minus[k]) / h - ad[k]));
  return e;
}

struct Row {
  std::string param, scheme, channel;
  double rel_step = 0, rel_error = kNaN, max_abs_ad = 0, wall = 0;
  std::string error;
};

// "1e-03 .. 1e-08" (the steps whose error is within tol; gaps listed separately).
std::string stepRanges(const std::vector<double>& steps, const std::vector<double>& err, double tol) {
  std::string out;
  size_t i = 0;
  char buf[64];
  while (i < steps.size()) {
    if (!(err[i] <= tol)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < steps.size() && err[j + 1] <= tol) ++j;
    if (!out.empty()) out += ", ";
    if (j == i) std::snprintf(buf, sizeof buf, "%.0e", steps[i]);
    else std::snprintf(buf, sizeof buf, "%.0e .. %.0e", steps[i], steps[j]);
    out += buf;
    i = j + 1;
  }
  return out.empty() ? "none" : out;
}

}  // namespace

void registerFdStudy(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fd-study", "Finite-difference step study: forward and central differences against direct differentiation");
  static std::string file, maneuver, params, channels = "q.chassis.z", steps_s, out;
  static std::vector<std::string> sets;
  static double t_end = 0, rtol = 0, atol = 0, ad_rtol = 0, ad_atol = 0, tol = 1e-4;
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--maneuver", maneuver, "Maneuver file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--params", params, "Comma-separated parameter names")->required();
  cmd->add_option("--channel", channels, "Channel(s), comma-separated: q.<coord>, qd.<coord>, pos.<body>.x|y|z")
      ->capture_default_str();
  cmd->add_option("--steps", steps_s, "Relative steps h/|b|, comma-separated (default 1e-1,1e-2,...,1e-12)");
  cmd->add_option("--t-end", t_end, "End time [s] (default: the maneuver's)")->check(kFinitePositive);
  cmd->add_option("--rtol", rtol, "Relative tolerance (default: the maneuver's)")->check(kFinitePositive);
  cmd->add_option("--atol", atol, "Absolute tolerance (default: the maneuver's)")->check(kFinitePositive);
  cmd->add_option("--ad-rtol", ad_rtol, "Relative tolerance of the AD reference run (default: as the FD runs)")
      ->check(kFinitePositive);
  cmd->add_option("--ad-atol", ad_atol, "Absolute tolerance of the AD reference run (default: as the FD runs)")
      ->check(kFinitePositive);
  cmd->add_option("--tol", tol, "Relative error the summary counts as acceptable")->capture_default_str()
      ->check(kFinitePositive);
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->add_option("--out", out, "Result file (.csv)")->required();
  cmd->callback([] {
    if (out.size() < 5 || out.substr(out.size() - 4) != ".csv")
      throw InputError(out, "--out", "output file must end in .csv");
    std::vector<double> steps;
    if (steps_s.empty())
      for (int e = 1; e <= 12; ++e) steps.push_back(std::pow(10.0, -e));
    else steps = parseSteps(steps_s);
    const std::vector<std::string> chans = splitCommaList(channels);
    if (chans.empty()) throw InputError("", "--channel", "no channel given");
    const std::vector<std::string> names = splitCommaList(params);
    if (names.empty()) throw InputError("", "--params", "no parameter given");

    Maneuver man = loadManeuver(maneuver);
    if (t_end > 0) man.t_end = t_end;
    if (rtol > 0) man.integrator.rtol = rtol;
    if (atol > 0) man.integrator.atol = atol;
    const SimulationOptions opt = maneuverOptions(man);
    SimulationOptions ad_opt = opt;
    if (ad_rtol > 0) ad_opt.integrator.rtol = ad_rtol;
    if (ad_atol > 0) ad_opt.integrator.atol = ad_atol;
    const std::map<std::string, double> base_sets = parseSets(sets);
    const Model m = applyManeuver(loadModel(file, base_sets), man);
    const std::vector<int> sel = selectParameters(m, names);

    std::printf("%s, %s: t = 0 .. %g s; FD runs rtol %g, atol %g; AD reference rtol %g, atol %g\n", m.name.c_str(),
                man.name.c_str(), opt.t_end, opt.integrator.rtol, opt.integrator.atol, ad_opt.integrator.rtol,
                ad_opt.integrator.atol);
    const Run base = perturbedRun(file, man, opt, base_sets, "", std::nullopt);
    if (!base.error.empty()) throw NumericalError(0.0, "the nominal run failed: " + base.error);
    for (const std::string& c : chans) channelValues(base.r, c, file);  // unknown channel: fail early
    std::printf("nominal run: %ld steps, %.3f s wall\n", base.r.stats.steps, base.r.wall_seconds);

    std::vector<Row> rows;
    std::vector<std::string> summary;
    for (size_t j = 0; j < sel.size(); ++j) {
      const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
      const double b = p.value;
      const SensitivityResult ad = simulateWithSensitivities(m, ad_opt, {sel[j]});
      std::vector<const std::vector<double>*> ref;
      std::vector<double> scale;
      for (const std::string& c : chans) {
        const std::vector<double>* v = ad.find(0, c);
        if (!v) throw InputError(file, "--channel " + c, "no sensitivity channel \"" + c + "\"");
        ref.push_back(v);
        double s = 0;
        for (double x : *v) s = std::max(s, std::abs(x));
        scale.push_back(s);
      }
      std::printf("\n%s = %g %s: AD reference %ld steps, %.3f s wall\n", p.name.c_str(), b, p.unit.c_str(),
                  ad.simulation.stats.steps, ad.simulation.wall_seconds);
      for (size_t c = 0; c < chans.size(); ++c)
        std::printf("  max|d %s / d %s| = %.6g\n", chans[c].c_str(), p.name.c_str(), scale[c]);
      std::printf("  %-9s %-22s %9s %9s | %-22s %9s %9s\n", "h_rel", "forward rel. error", "steps b+h", "wall [s]",
                  "central rel. error", "steps b-h", "wall [s]");

      std::vector<std::vector<double>> err_fwd(chans.size()), err_cen(chans.size());
      for (double hr : steps) {
        const double h_nominal = hr * (b != 0 ? std::abs(b) : 1.0);
        const double bp = b + h_nominal, bm = b - h_nominal;
        const Run plus = perturbedRun(file, man, opt, base_sets, p.name, bp);
        const Run minus = perturbedRun(file, man, opt, base_sets, p.name, bm);
        const double hf = bp - b, hc = bp - bm;  // steps actually taken (representable)
        const double wall_f = plus.r.wall_seconds, wall_c = plus.r.wall_seconds + minus.r.wall_seconds;
        std::string line_f, line_c;
        for (size_t c = 0; c < chans.size(); ++c) {
          Row f{p.name, "forward", chans[c], hr, kNaN, scale[c], wall_f, plus.error};
          Row ce{p.name, "central", chans[c], hr, kNaN, scale[c], wall_c,
                 plus.error.empty() ? minus.error : plus.error};
          auto rel = [&](double e) {
            return scale[c] > 0 ? e / scale[c] : (e > 0 ? std::numeric_limits<double>::infinity() : 0.0);
          };
          if (plus.error.empty())
            f.rel_error = rel(maxAbsError(channelValues(plus.r, chans[c], file), channelValues(base.r, chans[c], file),
                                          hf, *ref[c]));
          if (ce.error.empty())
            ce.rel_error = rel(maxAbsError(channelValues(plus.r, chans[c], file),
                                           channelValues(minus.r, chans[c], file), hc, *ref[c]));
          err_fwd[c].push_back(f.rel_error);
          err_cen[c].push_back(ce.rel_error);
          rows.push_back(f);
          rows.push_back(ce);
          char buf[64];
          std::snprintf(buf, sizeof buf, c ? " %.2e" : "%.2e", f.rel_error);
          line_f += buf;
          std::snprintf(buf, sizeof buf, c ? " %.2e" : "%.2e", ce.rel_error);
          line_c += buf;
        }
        std::printf("  %-9.0e %-22s %9ld %9.3f | %-22s %9ld %9.3f\n", hr, line_f.c_str(), plus.r.stats.steps, wall_f,
                    line_c.c_str(), minus.r.stats.steps, wall_c);
        if (!plus.error.empty()) std::printf("    run at b + h failed: %s\n", plus.error.c_str());
        if (!minus.error.empty()) std::printf("    run at b - h failed: %s\n", minus.error.c_str());
      }
      for (size_t c = 0; c < chans.size(); ++c)
        for (int s = 0; s < 2; ++s) {
          const std::vector<double>& e = s == 0 ? err_fwd[c] : err_cen[c];
          size_t best = 0;
          for (size_t i = 1; i < e.size(); ++i)
            if (e[i] < e[best] || std::isnan(e[best])) best = i;
          char buf[512];
          std::snprintf(buf, sizeof buf, "  %-10s %-8s %-22s best h_rel %.0e: %.2e; within %.0e: %s", p.name.c_str(),
                        s == 0 ? "forward" : "central", chans[c].c_str(), steps[best], e[best], tol,
                        stepRanges(steps, e, tol).c_str());
          summary.push_back(buf);
        }
    }
    std::printf("\nsummary (relative error max_t|FD - AD| / max_t|AD|):\n");
    for (const std::string& s : summary) std::printf("%s\n", s.c_str());

    const std::string stem = std::filesystem::path(maneuver).stem().string();
    writeFileAtomically(out, [&](std::ostream& os) {
      os << "parameter,rel_step,scheme,rel_error,max_abs_ad,channel,maneuver,wall_seconds\n" << std::setprecision(10);
      for (const Row& r : rows)
        os << r.param << ',' << r.rel_step << ',' << r.scheme << ',' << r.rel_error << ',' << r.max_abs_ad << ','
           << r.channel << ',' << stem << ',' << r.wall << '\n';
    });
    std::printf("wrote %s (%zu rows)\n", out.c_str(), rows.size());
  });
}

}  // namespace camber::app
