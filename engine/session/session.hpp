#pragma once
// The engine's façade for interactive front ends. The Qt application (gui/) and `camber render`
// talk to the engine through this header, engine/render/*.hpp, and the plain types they name
// (Project, Model, Channel, SimulationResult, RunControl, results documents as JSON), never
// through the formulation's internals. Nothing here knows Qt.
//
//   ProjectDocument  a project as its editable JSON document ("camber-project/1",
//                    docs/projects.md): parameters, bounds, design flags and maneuvers edited in
//                    place; validated by the engine's own loader (loadProject's rules).
//   runManeuver      one maneuver of a project at its current values: the model as run and every
//                    output channel (what the time-history view and the 3D view show).
//   runSensitivity   a sensitivity analysis, as a results document (docs/results-format.md).
//   runStudy         one study of the project, or all of them, as a results document.
//
// Runs honour the RunControl passed in (cancel, progress) and throw Cancelled when cancelled,
// InputError (bad input: file, JSON pointer, expectation) or NumericalError (time, cause).
// ADOL-C is process-global: run at most one sensitivity or gradient study at a time.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/errors.hpp"
#include "engine/core/run_control.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/model/model.hpp"
#include "engine/project/project.hpp"

namespace camber::session {

// One row of the parameter table: a model parameter with the project's settings applied.
struct ParameterRow {
  std::string name, unit, description;
  double value = 0.0;        // as the project runs it (the override when there is one) [unit]
  double model_value = 0.0;  // the model file's value [unit]
  bool overridden = false;   // the project sets it ("set")
  double lower = 0.0, upper = 0.0;  // the design bounds the project would use [unit]
  bool bounds_overridden = false;   // explicit bounds in the project ("design"/"bounds")
  bool design_variable = false;     // listed in the project's design parameters
  bool model_design = true;         // the model marks it a design parameter (default for sensitivities)
};

// An editable project. Every edit keeps the document valid JSON but not necessarily a valid
// project: project() says what is wrong, exactly as `camber run` would.
class ProjectDocument {
 public:
  // Reads a project file: InputError when it cannot be read or parsed, or is not a valid project
  // (the loader's message). The document is kept as read.
  static ProjectDocument open(const std::string& path);
  // A new project for a model file: the model, the given maneuver files (inline copies), every
  // model design parameter as a design variable and a sensitivity study. Not saved.
  static ProjectDocument fromModel(const std::string& model_path, const std::vector<std::string>& maneuver_files,
                                   const std::string& project_path);
  // From a document (the GUI's undo stack restores snapshots); `file` anchors relative paths.
  ProjectDocument(nlohmann::json doc, std::string file);

  const nlohmann::json& json() const { return doc_; }
  const std::string& file() const { return file_; }  // absolute
  // Moves the document to another file (Save As): relative model and maneuver paths are rewritten
  // so that they still name the same files.
  void setFile(const std::string& path);
  // The text to save: 2-space indented JSON and a final newline (the GUI writes it with QSaveFile).
  std::string text() const;

  // Validates and loads, as loadProject(file()) would on the saved text (InputError otherwise).
  Project project() const;
  // The model as the project sets it (overrides applied; InputError naming the model file).
  Model model() const;

  std::vector<ParameterRow> parameters() const;
  // Edits. Each throws InputError (naming the project and the JSON pointer it would write) when
  // the name is unknown or the value is not finite or outside what the parameter allows
  // (positive masses, lengths, ...: the model loader's checks on the edited model).
  void setValue(const std::string& name, double value);
  void clearValue(const std::string& name);  // back to the model file's value
  void setBounds(const std::string& name, double lower, double upper);  // lower < upper, finite
  void setDesignVariable(const std::string& name, bool on);
  // The design point of a study result ({"x", "b", ...} of docs/results-format.md) in `results`
  // applied as values ("set") of the design variables named by results["design_variables"].
  void applyDesignPoint(const nlohmann::json& results, const nlohmann::json& point);

  // Maneuvers: the resolved maneuver document of entry i (the file's content for a file entry).
  size_t maneuverCount() const;
  nlohmann::json maneuver(size_t i) const;
  std::string maneuverName(size_t i) const;
  std::string maneuverKind(size_t i) const;  // "step_steer", "speed_bumps", "straight"
  // Replaces entry i by an inline maneuver (the file it came from is not touched); validated
  // first (InputError naming the entry's JSON pointer, nothing changed on error).
  void setManeuver(size_t i, const nlohmann::json& maneuver);

  std::vector<std::string> studyNames() const;

 private:
  nlohmann::json doc_;
  std::string file_;
};

// A maneuver run at the project's current values.
struct ManeuverRun {
  std::string maneuver;  // its name
  std::string kind;      // "step_steer", "speed_bumps", "straight"
  Model model;           // as run (overrides and maneuver applied): build the 3D scene from it
  SimulationResult result;  // channels[0] is time; units per channel
  double cpu_seconds = 0.0;
};
ManeuverRun runManeuver(const Project& p, size_t maneuver, RunControl* control = nullptr);

// The sensitivity analysis of every maneuver of the project for `parameters` (empty: the model's
// design parameters), with sensitivity time histories of the top `histories` parameters: a
// results document whose "studies" holds one study of kind "sensitivity" (the charts'
// sensitivityRankingChart / sensitivityHistoryChart read it).
nlohmann::json runSensitivity(const Project& p, const std::vector<std::string>& parameters, int histories,
                              RunControl* control = nullptr);

// One study of the project by name, or every study in order when `study` is empty, on this
// thread (serial executor, no journal): the results document of `camber run`.
nlohmann::json runStudy(const Project& p, const std::string& study, RunControl* control = nullptr);

}  // namespace camber::session
