#include "engine/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>

#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/study/executor.hpp"
#include "engine/study/runner.hpp"

namespace camber::session {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(fs::path(path), ec), ec);
  return a.empty() ? path : a.string();
}

// A path member of the document resolved against the project's folder (absolute), or "".
std::string resolveMember(const Json& v, const std::string& dir) {
  if (!v.is_string()) return "";
  fs::path f(v.get<std::string>());
  if (f.is_relative()) f = fs::path(dir) / f;
  return absolute(f.string());
}

// `target` written relative to `dir` when that is possible, absolute otherwise.
std::string relativeTo(const std::string& target, const std::string& dir) {
  std::error_code ec;
  const fs::path r = fs::relative(fs::path(target), fs::path(dir), ec);
  return ec || r.empty() ? target : r.generic_string();
}

std::string kindName(Maneuver::Kind k) {
  switch (k) {
    case Maneuver::Kind::StepSteer: return "step_steer";
    case Maneuver::Kind::SpeedBumps: return "speed_bumps";
    case Maneuver::Kind::Straight: return "straight";
    case Maneuver::Kind::SteadyState: return "steady_state";
    case Maneuver::Kind::LaneChange: return "lane_change";
  }
  return "straight";
}

// Study progress (the runner's Progress) as fractions of the current study phase through the
// run's RunControl; each evaluation is a nested task so that the simulations inside it report
// their time within it.
class ControlProgress : public Progress {
 public:
  void begin(const std::string& study, const std::string& what, size_t total) override {
    scope_.reset();
    label_ = study + " (" + what + ")";
    total_ = std::max<size_t>(total, 1);
    open(0);
    reportProgress(0.0, "");
  }
  void advance(size_t done, const std::string& note) override {
    scope_.reset();
    open(std::min(done, total_));
    reportProgress(0.0, note);
  }
  void end(const std::string& summary) override {
    scope_.reset();
    reportProgress(1.0, label_ + ": " + summary);
  }

 private:
  void open(size_t done) {
    const double n = static_cast<double>(total_);
    scope_ = std::make_unique<ProgressScope>(label_ + " " + std::to_string(std::min(done + 1, total_)) + " of " +
                                                 std::to_string(total_),
                                             static_cast<double>(done) / n, static_cast<double>(done + 1) / n);
  }
  std::unique_ptr<ProgressScope> scope_;
  std::string label_;
  size_t total_ = 1;
};

Json runWithContext(RunControl* control, const std::function<Json(const RunContext&)>& body) {
  ScopedRunControl scoped(control);
  pollCancel();
  auto exec = makeExecutor(1);
  ControlProgress progress;
  RunContext ctx;
  ctx.executor = exec.get();
  ctx.progress = &progress;
  return body(ctx);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ProjectDocument

ProjectDocument::ProjectDocument(Json doc, std::string file) : doc_(std::move(doc)), file_(absolute(file)) {}

ProjectDocument ProjectDocument::open(const std::string& path) {
  ProjectDocument d(JsonIn::parseFile(path), path);
  (void)d.project();  // the loader's validation: a document that opens is one that runs
  return d;
}

ProjectDocument ProjectDocument::fromModel(const std::string& model_path, const std::vector<std::string>& maneuver_files,
                                           const std::string& project_path) {
  const std::string project_file = absolute(project_path);
  const std::string dir = fs::path(project_file).parent_path().string();
  const Model m = loadModel(model_path);
  Json design = Json::array();
  for (const Parameter& q : m.parameters)
    if (q.design) design.push_back(q.name);
  Json maneuvers = Json::array();
  for (const std::string& f : maneuver_files) maneuvers.push_back({{"inline", JsonIn::parseFile(f)}});
  Json doc = {{"format", kProjectFormat},
              {"name", fs::path(model_path).stem().string()},
              {"description", "New project for " + fs::path(model_path).filename().string()},
              {"model", relativeTo(absolute(model_path), dir)},
              {"maneuvers", maneuvers},
              {"design", {{"parameters", design}}},
              {"studies", Json::array({{{"kind", "sensitivity"}, {"name", "sensitivity"}}})}};
  return ProjectDocument(std::move(doc), project_file);
}

void ProjectDocument::setFile(const std::string& path) {
  const std::string old_dir = fs::path(file_).parent_path().string();
  const std::string new_file = absolute(path);
  const std::string new_dir = fs::path(new_file).parent_path().string();
  if (doc_.is_object()) {
    if (doc_.contains("model") && doc_["model"].is_string())
      doc_["model"] = relativeTo(resolveMember(doc_["model"], old_dir), new_dir);
    if (doc_.contains("maneuvers") && doc_["maneuvers"].is_array())
      for (Json& e : doc_["maneuvers"])
        if (e.is_object() && e.contains("file") && e["file"].is_string())
          e["file"] = relativeTo(resolveMember(e["file"], old_dir), new_dir);
  }
  file_ = new_file;
}

std::string ProjectDocument::text() const { return doc_.dump(2) + "\n"; }

Project ProjectDocument::project() const { return parseProject(doc_, file_); }

Model ProjectDocument::model() const {
  const Project p = project();
  return loadModel(p.model_file, p.overrides);
}

namespace {

// The model file named by the document (InputError naming /model when it cannot be found).
std::string modelFileOf(const Json& doc, const std::string& file) {
  const std::string dir = fs::path(file).parent_path().string();
  if (!doc.is_object() || !doc.contains("model")) throw InputError(file, "/model", "missing required member \"model\"");
  const std::string m = resolveMember(doc["model"], dir);
  std::error_code ec;
  if (m.empty() || !fs::is_regular_file(m, ec))
    throw InputError(file, "/model", "expected the path of a model file (relative to the project file)");
  return m;
}

std::map<std::string, double> numbersOf(const Json& doc, const char* a, const char* b = nullptr) {
  std::map<std::string, double> out;
  const Json* j = &doc;
  if (!j->is_object() || !j->contains(a)) return out;
  j = &(*j)[a];
  if (b) {
    if (!j->is_object() || !j->contains(b)) return out;
    j = &(*j)[b];
  }
  if (!j->is_object()) return out;
  for (auto it = j->begin(); it != j->end(); ++it)
    if (it->is_number()) out[it.key()] = it->get<double>();
  return out;
}

// The parameter values the project sets: "set" and "design"/"fixed" (the loader's overrides).
std::map<std::string, double> overridesOf(const Json& doc) {
  std::map<std::string, double> sets = numbersOf(doc, "set");
  for (const auto& [n, v] : numbersOf(doc, "design", "fixed")) sets[n] = v;
  return sets;
}

}  // namespace

std::vector<ParameterRow> ProjectDocument::parameters() const {
  const Model m = loadModel(modelFileOf(doc_, file_));
  std::map<std::string, double> sets = overridesOf(doc_);
  double lo_f = 0.5, hi_f = 1.5;
  std::set<std::string> design;
  std::map<std::string, std::pair<double, double>> bounds;
  if (doc_.contains("design") && doc_["design"].is_object()) {
    const Json& d = doc_["design"];
    if (d.contains("default_bounds") && d["default_bounds"].is_array() && d["default_bounds"].size() == 2 &&
        d["default_bounds"][0].is_number() && d["default_bounds"][1].is_number()) {
      lo_f = d["default_bounds"][0].get<double>();
      hi_f = d["default_bounds"][1].get<double>();
    }
    if (d.contains("parameters") && d["parameters"].is_array())
      for (const Json& n : d["parameters"])
        if (n.is_string()) design.insert(n.get<std::string>());
    if (d.contains("bounds") && d["bounds"].is_object())
      for (auto it = d["bounds"].begin(); it != d["bounds"].end(); ++it)
        if (it->is_array() && it->size() == 2 && (*it)[0].is_number() && (*it)[1].is_number())
          bounds[it.key()] = {(*it)[0].get<double>(), (*it)[1].get<double>()};
  }
  std::vector<ParameterRow> rows;
  for (const Parameter& q : m.parameters) {
    ParameterRow r;
    r.name = q.name;
    r.unit = q.unit;
    r.description = q.description;
    r.model_value = q.value;
    r.overridden = sets.count(q.name) > 0;
    r.value = r.overridden ? sets[q.name] : q.value;
    r.model_design = q.design;
    r.design_variable = design.count(q.name) > 0;
    if (auto it = bounds.find(q.name); it != bounds.end()) {
      r.lower = it->second.first;
      r.upper = it->second.second;
      r.bounds_overridden = true;
    } else {  // as the study runner derives them (designVariables): factors of the value run
      r.lower = std::min(lo_f * r.value, hi_f * r.value);
      r.upper = std::max(lo_f * r.value, hi_f * r.value);
    }
    rows.push_back(r);
  }
  return rows;
}

void ProjectDocument::setValue(const std::string& name, double value) {
  const std::string mf = modelFileOf(doc_, file_);
  const bool fixed = doc_.contains("design") && doc_["design"].is_object() && doc_["design"].contains("fixed") &&
                     doc_["design"]["fixed"].is_object() && doc_["design"]["fixed"].contains(name);
  const std::string where = fixed ? "/design/fixed/" + name : "/set/" + name;
  if (!std::isfinite(value)) throw InputError(file_, where, "expected a finite number for \"" + name + "\"");
  const Model m = loadModel(mf);
  if (m.findParameter(name) < 0) throw InputError(file_, where, "unknown parameter \"" + name + "\" (not in " + mf + ")");
  std::map<std::string, double> sets = overridesOf(doc_);
  sets[name] = value;
  try {
    (void)loadModel(mf, sets);  // the loader's checks on the edited model
  } catch (const InputError& e) {
    throw InputError(file_, where, std::string("the model refuses ") + name + " = " + formatNumber(value) + ": " + e.what());
  }
  if (fixed) doc_["design"]["fixed"][name] = value;
  else doc_["set"][name] = value;
}

void ProjectDocument::clearValue(const std::string& name) {
  if (doc_.contains("set") && doc_["set"].is_object()) {
    doc_["set"].erase(name);
    if (doc_["set"].empty()) doc_.erase("set");
  }
  if (doc_.contains("design") && doc_["design"].is_object() && doc_["design"].contains("fixed") &&
      doc_["design"]["fixed"].is_object()) {
    doc_["design"]["fixed"].erase(name);
    if (doc_["design"]["fixed"].empty()) doc_["design"].erase("fixed");
  }
}

void ProjectDocument::setBounds(const std::string& name, double lower, double upper) {
  const std::string where = "/design/bounds/" + name;
  if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper))
    throw InputError(file_, where, "expected finite bounds [lower, upper] with lower < upper (in the parameter's unit)");
  const Model m = loadModel(modelFileOf(doc_, file_));
  if (m.findParameter(name) < 0) throw InputError(file_, where, "unknown parameter \"" + name + "\"");
  doc_["design"]["bounds"][name] = {lower, upper};
}

void ProjectDocument::setDesignVariable(const std::string& name, bool on) {
  const Model m = loadModel(modelFileOf(doc_, file_));
  if (m.findParameter(name) < 0) throw InputError(file_, "/design/parameters", "unknown parameter \"" + name + "\"");
  Json& d = doc_["design"];
  if (d.contains("from_ranking"))
    throw InputError(file_, "/design/from_ranking",
                     "the design variables are chosen by the ranking (from_ranking): remove it to pick them by name");
  Json& list = d["parameters"];
  if (!list.is_array()) list = Json::array();
  auto it = std::find(list.begin(), list.end(), Json(name));
  if (on && it == list.end()) list.push_back(name);
  if (!on && it != list.end()) list.erase(it);
}

void ProjectDocument::applyDesignPoint(const Json& results, const Json& point) {
  if (!results.contains("design_variables") || !results["design_variables"].is_array())
    throw InputError(file_, "", "the results hold no design_variables");
  if (!point.contains("b") || !point["b"].is_array())
    throw InputError(file_, "", "the design point holds no parameter values (b)");
  const Json& vars = results["design_variables"];
  const Json& b = point["b"];
  if (b.size() != vars.size())
    throw InputError(file_, "", "the design point has " + std::to_string(b.size()) + " values for " +
                                    std::to_string(vars.size()) + " design variables");
  ProjectDocument next = *this;
  for (size_t j = 0; j < vars.size(); ++j) {
    const std::string n = vars[j].at("name").get<std::string>();
    // The bounds the results were computed with stay: the design space does not move with the point.
    if (!(next.doc_.contains("design") && next.doc_["design"].contains("bounds") && next.doc_["design"]["bounds"].contains(n)))
      next.setBounds(n, vars[j].at("lower").get<double>(), vars[j].at("upper").get<double>());
    next.setValue(n, b[j].get<double>());
  }
  *this = std::move(next);
}

size_t ProjectDocument::maneuverCount() const {
  return doc_.contains("maneuvers") && doc_["maneuvers"].is_array() ? doc_["maneuvers"].size() : 0;
}

Json ProjectDocument::maneuver(size_t i) const {
  if (i >= maneuverCount()) throw InputError(file_, "/maneuvers", "no maneuver " + std::to_string(i));
  const Json& e = doc_["maneuvers"][i];
  if (e.contains("inline")) return e["inline"];
  const std::string f = resolveMember(e.value("file", Json()), fs::path(file_).parent_path().string());
  if (f.empty()) throw InputError(file_, "/maneuvers/" + std::to_string(i), "expected \"file\" or \"inline\"");
  return JsonIn::parseFile(f);
}

std::string ProjectDocument::maneuverName(size_t i) const {
  return parseManeuver(maneuver(i), file_, "/maneuvers/" + std::to_string(i)).name;
}

std::string ProjectDocument::maneuverKind(size_t i) const {
  return kindName(parseManeuver(maneuver(i), file_, "/maneuvers/" + std::to_string(i)).kind);
}

void ProjectDocument::setManeuver(size_t i, const Json& m) {
  if (i >= maneuverCount()) throw InputError(file_, "/maneuvers", "no maneuver " + std::to_string(i));
  (void)parseManeuver(m, file_, "/maneuvers/" + std::to_string(i) + "/inline");
  Json entry = {{"inline", m}};
  const Json& old = doc_["maneuvers"][i];
  if (old.contains("objective")) entry["objective"] = old["objective"];
  doc_["maneuvers"][i] = std::move(entry);
}

std::vector<std::string> ProjectDocument::studyNames() const {
  std::vector<std::string> out;
  if (doc_.contains("studies") && doc_["studies"].is_array())
    for (const Json& s : doc_["studies"])
      if (s.is_object() && s.contains("name") && s["name"].is_string()) out.push_back(s["name"].get<std::string>());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Runs

ManeuverRun runManeuver(const Project& p, size_t i, RunControl* control) {
  if (i >= p.maneuvers.size())
    throw InputError(p.file, "/maneuvers", "no maneuver " + std::to_string(i) + " (the project has " +
                                               std::to_string(p.maneuvers.size()) + ")");
  ScopedRunControl scoped(control);
  pollCancel();
  const double cpu0 = threadCpuSeconds();
  const Maneuver& man = p.maneuvers[i].maneuver;
  ProgressScope scope(man.name, 0.0, 1.0);
  ManeuverRun run;
  run.maneuver = man.name;
  run.kind = kindName(man.kind);
  run.model = applyManeuver(loadModel(p.model_file, p.overrides), man);
  run.result = simulate(run.model, maneuverOptions(man));
  run.cpu_seconds = threadCpuSeconds() - cpu0;
  reportProgress(1.0, "done");
  return run;
}

Json runSensitivity(const Project& p, const std::vector<std::string>& parameters, int histories, RunControl* control) {
  return runWithContext(control, [&](const RunContext& ctx) {
    Project q = p;
    StudySpec s;
    s.kind = StudySpec::Kind::Sensitivity;
    s.name = "sensitivity";
    s.pointer = "/studies/0";
    s.parameters = parameters;
    s.histories = histories;
    q.studies = {s};
    const Model base = loadModel(q.model_file, q.overrides);
    VehicleEvaluator ve(q, designVariables(q, base, q.design.names));
    return runStudies(q, ve, ctx, &ve);
  });
}

Json runStudy(const Project& p, const std::string& study, RunControl* control) {
  Project q = p;
  if (!study.empty()) {
    auto it = std::find_if(q.studies.begin(), q.studies.end(), [&](const StudySpec& s) { return s.name == study; });
    if (it == q.studies.end()) throw InputError(p.file, "/studies", "no study named \"" + study + "\"");
    q.studies = {*it};
  }
  return runWithContext(control, [&](const RunContext& ctx) { return runProject(q, ctx); });
}

}  // namespace camber::session
