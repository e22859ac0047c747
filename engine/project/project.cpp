#include "engine/project/project.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/io/json_reader.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void fnv1a(uint64_t& h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
}

// A path in the project, relative to the project file's folder.
std::string resolve(const Project& p, const JsonIn& j) {
  const std::string s = j.string();
  if (s.empty()) j.fail("expected a file path, found an empty string");
  fs::path f(s);
  if (f.is_relative()) f = fs::path(p.dir) / f;
  std::error_code ec;
  if (!fs::is_regular_file(f, ec)) j.fail("no such file: " + f.string() + " (paths are relative to the project file)");
  return fs::weakly_canonical(f, ec).string();
}

int wholeNumber(const JsonIn& j, int lo, int hi) {
  const double v = j.number();
  if (v != std::floor(v) || v < lo || v > hi)
    j.fail("expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", found " +
           formatNumber(v));
  return static_cast<int>(v);
}

std::string oneOf(const JsonIn& j, std::initializer_list<const char*> allowed) {
  const std::string s = j.string();
  std::string list;
  for (const char* a : allowed) {
    if (s == a) return s;
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  j.fail("unknown value \"" + s + "\" (expected one of: " + list + ")");
}

std::vector<double> numberList(const JsonIn& j, size_t n, double lo, double hi) {
  j.requireArray();
  if (n && j.size() != n) j.fail("expected " + std::to_string(n) + " numbers, found " + std::to_string(j.size()));
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const double v = j.at(i).number();
    if (v < lo || v > hi) j.at(i).fail("expected a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
    out.push_back(v);
  }
  return out;
}

std::map<std::string, double> namedValues(const JsonIn& j, const Model& m) {
  j.requireObject();
  std::map<std::string, double> out;
  for (auto it = j.json().begin(); it != j.json().end(); ++it) {
    const JsonIn v = j[it.key()];
    if (m.findParameter(it.key()) < 0)
      v.fail("unknown parameter \"" + it.key() + "\" (the model " + m.file + " declares it under /parameters?)");
    out[it.key()] = v.number();
  }
  return out;
}

void parseOptimizerSettings(StudySpec& s, const JsonIn& j) {
  if (j.has("algorithm")) s.algorithm = oneOf(j["algorithm"], {"SLSQP", "MMA", "CCSAQ", "COBYLA", "ISRES"});
  if (j.has("gradients")) s.gradients = oneOf(j["gradients"], {"exact", "forward-difference", "none"});
  const bool derivative_free = s.algorithm == "COBYLA" || s.algorithm == "ISRES";
  if (!j.has("gradients") && derivative_free) s.gradients = "none";
  if (derivative_free && s.gradients != "none")
    j["gradients"].fail(s.algorithm + " is derivative-free: use \"gradients\": \"none\"");
  if (!derivative_free && s.gradients == "none")
    j["gradients"].fail(s.algorithm + " needs gradients: \"exact\" or \"forward-difference\"");
  if (j.has("max_evaluations")) s.max_evaluations = wholeNumber(j["max_evaluations"], 1, 100000);
  if (j.has("xtol")) s.xtol = j["xtol"].positive();
  if (j.has("ftol")) s.ftol = j["ftol"].positive();
  if (j.has("fd_step")) {
    s.fd_step = j["fd_step"].positive();
    if (s.fd_step > 0.1) j["fd_step"].fail("a forward-difference step above 0.1 of the design range is not a derivative");
  }
}

StudySpec parseStudy(const JsonIn& j, size_t nobj, std::set<std::string>& names) {
  StudySpec s;
  s.pointer = j.pointer();
  const std::string kind = oneOf(j["kind"], {"sensitivity", "sweep", "optimize", "pareto", "multistart"});
  s.name = j.has("name") ? j["name"].string() : kind;
  for (char c : s.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      j["name"].fail("a study name may hold only letters, digits, '-' and '_' (it names files), found \"" + s.name + "\"");
  if (s.name.empty()) j["name"].fail("a study name must not be empty");
  if (!names.insert(s.name).second)
    (j.has("name") ? j["name"] : j).fail("two studies are named \"" + s.name + "\" (give each a \"name\")");
  const auto opt_keys = {"kind", "name", "algorithm", "gradients", "max_evaluations", "xtol", "ftol", "fd_step"};
  auto keys = [&](std::initializer_list<const char*> extra) {
    std::vector<const char*> all(opt_keys);
    all.insert(all.end(), extra);
    // allowKeys takes an initializer_list: check by hand with the same message.
    for (auto it = j.json().begin(); it != j.json().end(); ++it) {
      bool ok = false;
      for (const char* a : all) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : all) list += std::string(list.empty() ? "" : ", ") + a;
        throw InputError(j.file(), j.pointer() + "/" + it.key(),
                         "unknown member \"" + it.key() + "\" for a " + kind + " study (allowed: " + list + ")");
      }
    }
  };
  if (kind == "sensitivity") {
    s.kind = StudySpec::Kind::Sensitivity;
    j.allowKeys({"kind", "name", "parameters", "histories", "rank_by", "measure"});
    if (j.has("parameters")) {
      const JsonIn p = j["parameters"];
      if (p.json().is_string()) {
        const std::string v = oneOf(p, {"design", "all"});
        s.parameters = {v};
      } else {
        for (size_t i = 0; i < p.size(); ++i) s.parameters.push_back(p.at(i).string());
      }
    }
    if (j.has("histories")) s.histories = wholeNumber(j["histories"], 0, 50);
    if (j.has("rank_by")) {
      const JsonIn r = j["rank_by"];
      if (r.json().is_string()) {
        oneOf(r, {"coordinates"});
      } else {
        if (r.size() == 0) r.fail("expected \"coordinates\" or a non-empty list of channel names or patterns");
        for (size_t i = 0; i < r.size(); ++i) {
          s.rank_by.push_back(r.at(i).string());
          if (s.rank_by.back().empty()) r.at(i).fail("expected a channel name or pattern ('*' matches any text)");
        }
      }
    }
    if (j.has("measure")) s.measure = oneOf(j["measure"], {"raw", "change"});
  } else if (kind == "sweep") {
    s.kind = StudySpec::Kind::Sweep;
    j.allowKeys({"kind", "name", "sample", "points"});
    if (j.has("sample")) s.sample = oneOf(j["sample"], {"sobol", "halton", "grid"});
    if (j.has("points")) s.points = wholeNumber(j["points"], 1, 1000000);
  } else if (kind == "optimize") {
    s.kind = StudySpec::Kind::Optimize;
    keys({"mode", "weights", "epsilon", "epsilon_objective", "start"});
    parseOptimizerSettings(s, j);
    if (j.has("mode")) s.mode = oneOf(j["mode"], {"minimax", "weighted", "epsilon"});
    if (s.mode == "weighted") {
      s.weights = j.has("weights") ? numberList(j["weights"], nobj, 0, 1e6) : std::vector<double>(nobj, 1.0);
      double sum = 0;
      for (double w : s.weights) sum += w;
      if (!(sum > 0)) j["weights"].fail("the weights must not all be zero");
    } else if (j.has("weights")) {
      j["weights"].fail("weights apply to \"mode\": \"weighted\" only");
    }
    if (s.mode == "epsilon") {
      if (j.has("epsilon_objective")) s.epsilon_objective = wholeNumber(j["epsilon_objective"], 0, static_cast<int>(nobj) - 1);
      s.epsilon = numberList(j["epsilon"], nobj, -1e6, 1e6);
    } else if (j.has("epsilon")) {
      j["epsilon"].fail("epsilon applies to \"mode\": \"epsilon\" only");
    }
  } else if (kind == "pareto") {
    s.kind = StudySpec::Kind::Pareto;
    keys({"points", "ranking"});
    parseOptimizerSettings(s, j);
    if (s.gradients == "none") j["algorithm"].fail("the Pareto front is traced with a gradient-based method");
    s.points = 7;
    if (j.has("points")) s.points = wholeNumber(j["points"], 3, 200);
    if (j.has("ranking")) s.ranking = j["ranking"].boolean();
    if (nobj != 2) j.fail("a Pareto front needs exactly two objectives (maneuvers); the project has " + std::to_string(nobj));
  } else {
    s.kind = StudySpec::Kind::Multistart;
    keys({"starts", "cluster_tolerance", "global", "global_evaluations"});
    parseOptimizerSettings(s, j);
    if (j.has("starts")) s.starts = wholeNumber(j["starts"], 1, 10000);
    if (j.has("cluster_tolerance")) s.cluster_tolerance = j["cluster_tolerance"].positive();
    if (j.has("global")) s.global = oneOf(j["global"], {"ISRES"});
    if (j.has("global_evaluations")) s.global_evaluations = wholeNumber(j["global_evaluations"], 10, 1000000);
  }
  if (j.has("start")) s.start = numberList(j["start"], 0, 0.0, 1.0);
  return s;
}

Project buildProject(nlohmann::json doc, const std::string& path, const std::string& bytes);

}  // namespace

Project loadProject(const std::string& path) {
  nlohmann::json doc = JsonIn::parseFile(path);
  return buildProject(std::move(doc), path, readBytes(path));
}

Project parseProject(const nlohmann::json& doc, const std::string& path) {
  return buildProject(doc, path, doc.dump(2) + "\n");
}

namespace {

Project buildProject(nlohmann::json doc, const std::string& path, const std::string& bytes) {
  Project p;
  std::error_code ec;
  p.file = fs::weakly_canonical(fs::path(path), ec).string();
  if (p.file.empty()) p.file = path;
  p.dir = fs::path(p.file).parent_path().string();
  p.document = std::move(doc);
  const JsonIn j(p.document, path);
  j.requireObject();
  j.allowKeys({"format", "name", "description", "model", "set", "maneuvers", "design", "constraints",
               "normalisation", "studies", "outputs"});
  const std::string format = j["format"].string();
  if (format != kProjectFormat)
    j["format"].fail("unknown project format \"" + format + "\" (this Camber reads \"" + kProjectFormat + "\")");
  p.name = j.has("name") ? j["name"].string() : fs::path(path).stem().string();
  if (j.has("description")) p.description = j["description"].string();

  // The model, with overrides checked against its parameters.
  p.model_file = resolve(p, j["model"]);
  const Model model = loadModel(p.model_file);
  if (j.has("set")) p.overrides = namedValues(j["set"], model);

  uint64_t h = 1469598103934665603ull;
  fnv1a(h, bytes);
  fnv1a(h, readBytes(p.model_file));

  const JsonIn ms = j["maneuvers"];
  if (ms.size() == 0) ms.fail("a project needs at least one maneuver");
  for (size_t i = 0; i < ms.size(); ++i) {
    const JsonIn e = ms.at(i);
    e.allowKeys({"file", "inline", "objective"});
    ProjectManeuver pm;
    if (e.has("file") == e.has("inline")) e.fail("give either \"file\" (a maneuver file) or \"inline\" (a maneuver)");
    if (e.has("file")) {
      pm.source = resolve(p, e["file"]);
      pm.maneuver = loadManeuver(pm.source);
      fnv1a(h, readBytes(pm.source));
    } else {
      pm.source = p.file + "#" + e.pointer() + "/inline";
      pm.maneuver = parseManeuver(e["inline"].json(), path, e.pointer() + "/inline");
    }
    const std::string natural = pm.maneuver.objective();
    if (natural.empty())
      e.fail("a straight run defines no objective without a \"comfort\" block: use a step_steer or speed_bumps "
             "maneuver, or give the run a comfort measure");
    pm.objective = e.has("objective") ? oneOf(e["objective"], {"handling", "comfort", "understeer", "path_error"}) : natural;
    if (pm.objective != natural)
      e["objective"].fail("a " + std::string(natural == "handling"     ? "step_steer"
                                             : natural == "understeer" ? "steady_state"
                                             : natural == "path_error" ? "lane_change"
                                                                       : "speed_bumps or straight") +
                          " maneuver defines the " + natural + " objective, not " + pm.objective);
    p.maneuvers.push_back(std::move(pm));
  }

  const JsonIn d = j["design"];
  d.allowKeys({"parameters", "from_ranking", "bounds", "default_bounds", "fixed"});
  if (d.has("parameters") == d.has("from_ranking"))
    d.fail("give either \"parameters\" (a list of names) or \"from_ranking\" (how many of the most influential)");
  if (d.has("parameters")) {
    const JsonIn names = d["parameters"];
    if (names.size() == 0) names.fail("expected at least one design parameter");
    std::set<std::string> seen;
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string n = names.at(i).string();
      if (model.findParameter(n) < 0) names.at(i).fail("unknown parameter \"" + n + "\" (not in " + p.model_file + ")");
      if (!seen.insert(n).second) names.at(i).fail("parameter \"" + n + "\" is listed twice");
      p.design.names.push_back(n);
    }
  } else {
    p.design.from_ranking = wholeNumber(d["from_ranking"], 1, static_cast<int>(model.parameters.size()));
  }
  if (d.has("default_bounds")) {
    const auto b = numberList(d["default_bounds"], 2, -1e6, 1e6);
    if (!(b[0] < 1.0 && b[1] > 1.0)) d["default_bounds"].fail("expected [lower, upper] factors with lower < 1 < upper");
    p.design.default_lower = b[0];
    p.design.default_upper = b[1];
  }
  if (d.has("bounds")) {
    const JsonIn bs = d["bounds"];
    bs.requireObject();
    for (auto it = bs.json().begin(); it != bs.json().end(); ++it) {
      const JsonIn b = bs[it.key()];
      const int pi = model.findParameter(it.key());
      if (pi < 0) b.fail("unknown parameter \"" + it.key() + "\"");
      const auto v = numberList(b, 2, -1e300, 1e300);
      if (!(v[0] < v[1])) b.fail("expected [lower, upper] with lower < upper (in the parameter's unit)");
      p.design.bounds[it.key()] = {v[0], v[1]};
    }
  }
  if (d.has("fixed")) {
    for (const auto& [n, v] : namedValues(d["fixed"], model)) {
      if (p.overrides.count(n)) d["fixed"][n].fail("\"" + n + "\" is also set under /set");
      for (const std::string& dn : p.design.names)
        if (dn == n) d["fixed"][n].fail("\"" + n + "\" is a design parameter: it cannot be fixed");
      p.overrides[n] = v;
    }
  }

  if (j.has("constraints")) {
    const JsonIn c = j["constraints"];
    c.allowKeys({"grip_limit", "min_load", "ks_rho", "use"});
    if (c.has("grip_limit")) p.constraint_options.grip_limit = c["grip_limit"].positive();
    if (c.has("min_load")) p.constraint_options.min_load = c["min_load"].number();
    if (c.has("ks_rho")) p.constraint_options.ks_rho = c["ks_rho"].positive();
    if (c.has("use")) {
      const JsonIn u = c["use"];
      p.use_grip = p.use_contact = false;
      for (size_t i = 0; i < u.size(); ++i) {
        const std::string s = oneOf(u.at(i), {"grip", "contact"});
        (s == "grip" ? p.use_grip : p.use_contact) = true;
      }
    }
  }
  if (j.has("normalisation"))
    p.normalisation = oneOf(j["normalisation"], {"initial", "none"}) == "initial" ? Normalisation::Initial : Normalisation::None;

  const JsonIn st = j["studies"];
  if (st.size() == 0) st.fail("a project needs at least one study");
  std::set<std::string> names;
  for (size_t i = 0; i < st.size(); ++i) p.studies.push_back(parseStudy(st.at(i), p.maneuvers.size(), names));
  for (const StudySpec& s : p.studies)
    if (s.start && p.design.from_ranking == 0 && s.start->size() != p.design.names.size())
      throw InputError(path, s.pointer + "/start",
                       "expected " + std::to_string(p.design.names.size()) + " normalised values, one per design parameter");

  if (j.has("outputs")) {
    const JsonIn o = j["outputs"];
    o.allowKeys({"figures", "html", "frames"});
    if (o.has("figures")) p.figures = o["figures"].boolean();
    if (o.has("html")) p.html = o["html"].boolean();
    if (o.has("frames")) {
      const JsonIn f = o["frames"];
      f.allowKeys({"count", "size", "camera", "forces"});
      if (f.has("count")) p.frames.count = wholeNumber(f["count"], 0, 100);
      if (f.has("size")) {
        const JsonIn sz = f["size"];
        if (!sz.json().is_array() || sz.size() != 2) sz.fail("expected [width, height] in pixels");
        p.frames.width = wholeNumber(sz.at(0), 16, 8192);
        p.frames.height = wholeNumber(sz.at(1), 16, 8192);
      }
      if (f.has("camera")) p.frames.camera = oneOf(f["camera"], {"chase", "side", "top", "iso"});
      if (f.has("forces")) p.frames.forces = f["forces"].boolean();
    }
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  p.hash = buf;
  return p;
}

}  // namespace

}  // namespace camber
