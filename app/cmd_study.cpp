// camber study DIR: Camber's main job on the bundled models. For now: simulate every bundled
// benchmark mechanism and print a summary table.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/integration/simulation.hpp"

namespace camber::app {

void registerStudy(CLI::App& app) {
  auto* cmd = app.add_subcommand("study", "Run Camber's main job on the bundled models and print a summary");
  static std::string dir = "models/benchmarks";
  cmd->add_option("dir", dir, "Folder with benchmark models (each may carry a \"run\" block)")->capture_default_str()
      ->check(CLI::ExistingDirectory);
  cmd->callback([] {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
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
      const SimulationResult res = simulate(m, opt);
      const auto& E = res.find("energy.total")->values;
      double drift = 0;
      for (double e : E) drift = std::max(drift, std::abs(e - E.front()));
      std::printf("%-26s %4d %5d %9.4g %8ld %8ld %12.3e %12.3e %9.3f\n", f.stem().string().c_str(), res.info.dof(),
                  res.info.redundant(), opt.t_end, res.stats.steps, res.rhs_evaluations, drift,
                  res.max_position_residual, res.wall_seconds);
    }
  });
}

}  // namespace camber::app
