#pragma once
// Projects (JSON, format "camber-project/1", documented in docs/projects.md): a model, its
// parameter overrides, the maneuvers with the objective each defines, the design variables with
// their bounds, the constraints and the studies to run, in order. A Project is constant once
// loaded; the study runner (engine/study) executes it. Validation names the file, the JSON
// pointer and what was expected, like the model loader.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/maneuvers/maneuver.hpp"
#include "engine/optimization/objectives.hpp"

namespace camber {

inline constexpr const char* kProjectFormat = "camber-project/1";

struct ProjectManeuver {
  Maneuver maneuver;
  std::string objective;  // "handling" (step_steer) or "comfort" (speed_bumps)
  std::string source;     // the maneuver file (absolute), or "<project>#/maneuvers/i" when inline
};

// A design variable: a model parameter varied in [lower, upper] (eq. 14 normalisation).
struct DesignVariable {
  std::string name, unit, description;
  int param = -1;  // index into the model's parameters
  double lower = 0, upper = 0, initial = 0;
  double toX(double b) const { return (b - lower) / (upper - lower); }
  double toB(double x) const { return lower + x * (upper - lower); }
};

// How the design variables are chosen: a list of names, or the N most influential parameters of
// the sensitivity ranking of the project's maneuvers (screening, resolved by the study runner).
struct DesignSpec {
  std::vector<std::string> names;
  int from_ranking = 0;                                   // 0: use `names`
  double default_lower = 0.5, default_upper = 1.5;        // × the initial value, for parameters
                                                          // without bounds declared in the model
  std::map<std::string, std::pair<double, double>> bounds;  // explicit bounds by name
};

enum class Normalisation { Initial, None };

struct StudySpec {
  enum class Kind { Sensitivity, Sweep, Optimize, Pareto, Multistart } kind = Kind::Sweep;
  std::string name;
  std::string pointer;  // JSON pointer of the study in the project (for messages)
  // sensitivity
  std::vector<std::string> parameters;  // empty: the model's design parameters
  int histories = 3;                    // sensitivity time histories of the top N parameters
  std::vector<std::string> rank_by;     // channels or patterns to rank on; empty: coordinates (Table 2)
  std::string measure = "raw";          // raw | change (from t = 0)
  // sweep
  std::string sample = "sobol";         // sobol | halton | grid
  int points = 64;                      // sobol/halton: points; grid: points per axis
  // optimize / pareto / multistart
  std::string mode = "minimax";         // minimax | weighted | epsilon
  std::string algorithm = "SLSQP";      // SLSQP | MMA | CCSAQ | COBYLA | ISRES
  std::string gradients = "exact";      // exact | forward-difference | none (derivative-free)
  std::vector<double> weights;          // weighted
  int epsilon_objective = 1;            // epsilon: minimise this objective ...
  std::vector<double> epsilon;          // ... with f_i <= epsilon_i for the others (normalised)
  std::optional<std::vector<double>> start;  // normalised start (default: the initial design)
  int max_evaluations = 60;
  double xtol = 1e-3, ftol = 1e-6;
  double fd_step = 1e-4;                // forward-difference step in x (normalised)
  // pareto
  bool ranking = false;                 // sensitivity ranking at every Pareto point
  // multistart
  int starts = 8;
  double cluster_tolerance = 0.05;      // distance in x under which two optima are the same
  std::string global;                   // "" or ISRES: a global run for comparison
  int global_evaluations = 200;
};

struct Project {
  std::string file, dir, name, description;
  std::string model_file;                   // absolute
  std::map<std::string, double> overrides;  // applied to the model before anything else
  std::vector<ProjectManeuver> maneuvers;
  DesignSpec design;
  ObjectiveOptions constraint_options;
  bool use_grip = true, use_contact = true;
  Normalisation normalisation = Normalisation::Initial;
  std::vector<StudySpec> studies;
  bool figures = true, html = true;
  // outputs.frames: frames of each maneuver rendered off screen into the report (count 0: none).
  struct Frames {
    int count = 0;                 // frames per maneuver, evenly spaced over the run
    int width = 960, height = 540;  // [pixels]
    std::string camera = "chase";  // chase | side | top | iso
    bool forces = false;           // tire forces as arrows
  } frames;
  std::string hash;  // of the project file and every file it names ("fnv1a64:..."")
  nlohmann::json document;  // the file as read (echoed into results)
};

// Load and validate (InputError with the file, the JSON pointer and what was expected). The
// model file and every maneuver file are loaded too, so a project that loads can run.
Project loadProject(const std::string& path);
// The same from a document in memory (an edited project not yet saved): `path` names the file in
// messages and anchors relative paths; the hash is that of the document saved as
// ProjectDocument::text() writes it (2-space indent and a final newline).
Project parseProject(const nlohmann::json& doc, const std::string& path);

}  // namespace camber
