#pragma once
// Each headless subcommand registers itself on the CLI11 application. A command's callback
// throws camber::InputError / NumericalError; main() prints them and exits non-zero.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/sensitivity/ranking.hpp"

namespace camber {
struct Project;
}

namespace camber::app {

void registerCheck(CLI::App& app);
void registerSimulate(CLI::App& app);
void registerStudy(CLI::App& app);
void registerEquilibrium(CLI::App& app);
void registerSensitivity(CLI::App& app);
void registerEvaluate(CLI::App& app);
void registerFdStudy(CLI::App& app);
void registerTire(CLI::App& app);
void registerKinematics(CLI::App& app);  // cmd_kinematics.cpp: suspension kinematic curves
void registerRun(CLI::App& app);
void registerGui(CLI::App& app);  // cmd_gui.cpp: starts camber-gui
void registerRender(CLI::App& app);  // cmd_render.cpp: the 3D scene off screen to PNG
// All of the above, with one subcommand required (cmd_all.cpp).
void registerAll(CLI::App& app);

// camber run's work (cmd_run.cpp): loads the project, runs it into `out` (default beside the
// project), writes results.json, the CSV tables and the report; returns the index.html path.
std::string runBatch(const std::string& project, const std::string& out, int jobs, bool resume, bool no_report);

// The frames of a project's "outputs": {"frames": ...} (cmd_render.cpp): every maneuver run at the
// project's values, `count` frames evenly over the run rendered off screen into
// DIR/figures/frame-<maneuver>-<k>.png; returns the results.json "frames" array (an entry with
// "error" for a maneuver that could not be rendered).
nlohmann::json renderFrames(const Project& p, const std::string& dir);

// The ranking of the paper's Table 2 as a printed table (cmd_sensitivity.cpp).
// Printed beside a ranking: the maneuver's objective and its normalised gradient per parameter.
struct RankingExtras {
  std::vector<int> params;
  std::vector<double> objective_gradient;  // d objective / d b̃, in the order of params
  std::string objective_name;
};
void printRanking(const std::string& title, const std::vector<RankEntry>& rank, const RankingExtras& extra = {});

}  // namespace camber::app
