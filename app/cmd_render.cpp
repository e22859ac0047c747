// camber render (PROJECT.json [--maneuver NAME|INDEX] | MODEL.json [--maneuver M.json])
//               [--time T | --frames N] [--size WxH] [--camera chase|side|top|iso] [--forces] --out FILE.png
// The 3D scene of a run (or of the assembled model) rendered off screen with OSMesa into PNG
// files (docs/rendering.md).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/commands.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/project/project.hpp"
#include "engine/render/camera.hpp"
#include "app/modules.hpp"
#include "engine/render/scene.hpp"
#include "engine/session/session.hpp"

namespace camber::app {

namespace {

namespace fs = std::filesystem;

struct Size {
  int width = 960, height = 540;
};

// "WxH", each a whole number in 16..8192.
Size parseSize(const std::string& s) {
  const std::string what = "must be WxH with W and H whole numbers of pixels in 16..8192, e.g. 960x540 (got \"" + s + "\")";
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= s.size()) throw InputError("", "--size", what);
  auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 5 || t.find_first_not_of("0123456789") != std::string::npos) throw InputError("", "--size", what);
    const int v = std::stoi(t);
    if (v < 16 || v > 8192) throw InputError("", "--size", what);
    return v;
  };
  return {number(s.substr(0, x)), number(s.substr(x + 1))};
}

double parseNumber(const std::string& s, const std::string& option, const std::string& what) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError("", option, what + " (got \"" + s + "\")");
}

bool endsWithPng(const std::string& p) {
  if (p.size() < 5) return false;
  std::string e = p.substr(p.size() - 4);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".png";
}

// FILE.png -> FILE-007.png
std::string framePath(const std::string& out, int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "-%03d", k);
  return out.substr(0, out.size() - 4) + buf + out.substr(out.size() - 4);
}

std::string kiloNewtons(double newtons) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g kN", newtons / 1000.0);
  return buf;
}

struct Options {
  std::string input, maneuver, time, frames, size = "960x540", camera = "chase", out;
  bool forces = false;
};

void renderCommand(const Options& o) {
  // The command line first (every mistake named before anything runs)
  if (o.input.empty()) throw InputError("", "PROJECT.json|MODEL.json", "give the project or model file to render");
  if (o.out.empty()) throw InputError("", "--out", "give the PNG file to write (--out FILE.png)");
  if (!endsWithPng(o.out)) throw InputError(o.out, "--out", "the image file must end in .png");
  const Size size = parseSize(o.size);
  const std::optional<render::CameraPreset> preset = render::parsePreset(o.camera);
  if (!preset) throw InputError("", "--camera", "unknown camera \"" + o.camera + "\" (expected chase, side, top or iso)");
  if (!o.time.empty() && !o.frames.empty()) throw InputError("", "--time/--frames", "give --time T or --frames N, not both");
  std::optional<double> time;
  int frames = 0;
  if (!o.time.empty()) time = parseNumber(o.time, "--time", "must be a time in s");
  if (!o.frames.empty()) {
    const double f = parseNumber(o.frames, "--frames", "must be a whole number of frames in 1..1000");
    if (f != std::floor(f) || f < 1 || f > 1000)
      throw InputError("", "--frames", "must be a whole number of frames in 1..1000 (got \"" + o.frames + "\")");
    frames = static_cast<int>(f);
  }
  std::error_code ec;
  if (!fs::is_regular_file(o.input, ec)) throw InputError(o.input, "", "no such file (expected a project or a model, JSON)");
  const nlohmann::json doc = JsonIn::parseFile(o.input);
  const bool is_project = doc.is_object() && doc.contains("format") && doc["format"].is_string() &&
                          doc["format"].get<std::string>().rfind("camber-project", 0) == 0;

  // The run (or none: the model as assembled)
  Model model;
  std::optional<SimulationResult> run;
  std::string what;
  const bool wants_run = time || frames > 0;
  if (is_project) {
    const Project p = loadProject(o.input);
    size_t index = 0;
    if (!o.maneuver.empty()) {
      bool found = false;
      for (size_t i = 0; i < p.maneuvers.size() && !found; ++i)
        if (p.maneuvers[i].maneuver.name == o.maneuver) {
          index = i;
          found = true;
        }
      if (!found && o.maneuver.find_first_not_of("0123456789") == std::string::npos && o.maneuver.size() < 6) {
        index = static_cast<size_t>(std::stoul(o.maneuver));
        found = index < p.maneuvers.size();
      }
      if (!found) {
        std::string list;
        for (size_t i = 0; i < p.maneuvers.size(); ++i)
          list += (i ? ", " : "") + std::to_string(i) + " \"" + p.maneuvers[i].maneuver.name + "\"";
        throw InputError(o.input, "--maneuver", "no maneuver \"" + o.maneuver + "\" in the project (by name or index: " + list + ")");
      }
    }
    if (p.maneuvers.empty()) throw InputError(o.input, "/maneuvers", "the project has no maneuver to render");
    session::ManeuverRun r = session::runManeuver(p, index);
    model = std::move(r.model);
    run = std::move(r.result);
    what = p.maneuvers[index].maneuver.name;
  } else if (!o.maneuver.empty()) {
    if (!fs::is_regular_file(o.maneuver, ec)) throw InputError(o.maneuver, "--maneuver", "no such maneuver file");
    const Maneuver man = loadManeuver(o.maneuver);
    model = applyManeuver(loadModel(o.input), man);
    run = simulate(model, maneuverOptions(man));
    what = man.name;
  } else {
    model = loadModel(o.input);
    if (wants_run) {
      // The model's own reference run ("run" block), as `camber study` runs the benchmarks
      if (!doc.contains("run") || !doc["run"].is_object() || !doc["run"].contains("t_end"))
        throw InputError(o.input, o.time.empty() ? "--frames" : "--time",
                         "the model has no \"run\" block with t_end: give --maneuver M.json for a run, or leave out "
                         "--time/--frames for the model as assembled at t = 0");
      const auto& rb = doc["run"];
      SimulationOptions so;
      so.t_end = rb.value("t_end", 1.0);
      so.dt_out = rb.value("dt_out", 0.01);
      so.integrator.rtol = rb.value("rtol", so.integrator.rtol);
      so.integrator.atol = rb.value("atol", so.integrator.atol);
      run = simulate(model, so);
      what = "the model's run block";
    } else {
      what = "assembled at t = 0";
    }
  }

  const render::Scene scene = render::buildScene(model, run ? &*run : nullptr);
  render::PoseSampler sampler(model, run ? &*run : nullptr);
  std::vector<double> times;
  const double t0 = sampler.startTime(), t1 = sampler.endTime();
  if (frames > 0) {
    for (int k = 0; k < frames; ++k) times.push_back(frames == 1 ? t0 : t0 + (t1 - t0) * k / (frames - 1));
  } else if (time) {
    if (*time < t0 - 1e-9 || *time > t1 + 1e-9)
      throw InputError("", "--time", "t = " + formatNumber(*time) + " s is outside the run (" + formatNumber(t0) + " .. " +
                                         formatNumber(t1) + " s)");
    times.push_back(*time);
  } else {
    times.push_back(t0);
  }

  render::RenderOptions ro;
  ro.forces = o.forces;
  const auto c0 = std::chrono::steady_clock::now();
  const std::unique_ptr<OffscreenContext> renderer = offscreenModule().open(4);  // libcamber-offscreen.so
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  double seconds = 0;
  for (size_t k = 0; k < times.size(); ++k) {
    const render::Pose pose = sampler.at(times[k]);
    const render::OrbitCamera cam = render::presetCamera(scene, pose, *preset, static_cast<double>(size.width) / size.height);
    const auto a = std::chrono::steady_clock::now();
    const render::Image img = renderer->render(scene, pose, cam, size.width, size.height, ro);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    const std::string path = frames > 0 ? framePath(o.out, static_cast<int>(k)) : o.out;
    renderer->writePng(path, img);
    std::printf("wrote %s (%d x %d, %s camera, t = %.4g s)\n", path.c_str(), size.width, size.height,
                render::presetName(*preset), pose.t);
  }
  std::printf("%s: %s; %zu frame%s in %.3f s (%.1f ms per frame; context %.3f s; %s)\n", model.name.c_str(), what.c_str(),
              times.size(), times.size() == 1 ? "" : "s", seconds, 1e3 * seconds / static_cast<double>(times.size()), setup,
              renderer->description().c_str());
  if (o.forces) {
    if (!run || scene.tires.empty()) std::printf("--forces: nothing to draw (%s)\n", scene.tires.empty() ? "the model has no tires" : "no run");
    else std::printf("tire force arrows: 1 m = %s\n", kiloNewtons(1.0 / scene.force_scale).c_str());
  }
  std::fflush(stdout);
}

// "ISO 7401 step steer, 80 km/h" -> "iso-7401-step-steer-80-km-h"
std::string slug(const std::string& name) {
  std::string out;
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

}  // namespace

nlohmann::json renderFrames(const Project& p, const std::string& dir) {
  nlohmann::json frames = nlohmann::json::array();
  if (p.frames.count <= 0 || p.maneuvers.empty()) return frames;
  const std::optional<render::CameraPreset> preset = render::parsePreset(p.frames.camera);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "figures", ec);
  std::unique_ptr<OffscreenContext> renderer;
  std::vector<std::string> used;
  for (size_t i = 0; i < p.maneuvers.size(); ++i) {
    const std::string name = p.maneuvers[i].maneuver.name;
    std::string stem = slug(name);
    if (stem.empty()) stem = "maneuver-" + std::to_string(i);
    if (std::find(used.begin(), used.end(), stem) != used.end()) stem += "-" + std::to_string(i);
    used.push_back(stem);
    const auto c0 = std::chrono::steady_clock::now();
    try {
      if (!renderer) renderer = offscreenModule().open(4);  // libcamber-offscreen.so
      const session::ManeuverRun run = session::runManeuver(p, i);
      const render::Scene scene = render::buildScene(run.model, &run.result);
      render::PoseSampler sampler(run.model, &run.result);
      render::RenderOptions ro;
      ro.forces = p.frames.forces;
      const double t0 = sampler.startTime(), t1 = sampler.endTime();
      const int n = p.frames.count;
      for (int k = 0; k < n; ++k) {
        const double t = n == 1 ? t0 : t0 + (t1 - t0) * k / (n - 1);
        const render::Pose pose = sampler.at(t);
        const render::OrbitCamera cam = render::presetCamera(
            scene, pose, preset.value_or(render::CameraPreset::Chase), static_cast<double>(p.frames.width) / p.frames.height);
        const render::Image img = renderer->render(scene, pose, cam, p.frames.width, p.frames.height, ro);
        char file[32];
        std::snprintf(file, sizeof file, "-%03d.png", k);
        const std::string rel = "figures/frame-" + stem + file;
        renderer->writePng((fs::path(dir) / rel).string(), img);
        frames.push_back({{"maneuver", name}, {"index", k}, {"t", t}, {"file", rel}, {"camera", p.frames.camera},
                          {"width", p.frames.width}, {"height", p.frames.height}, {"forces", p.frames.forces},
                          {"arrow_newtons_per_metre", p.frames.forces && scene.force_scale > 0 ? 1.0 / scene.force_scale : 0.0}});
      }
      std::fprintf(stderr, "camber run: frames: %s: %d frames %dx%d (%.1f s)\n", name.c_str(), n, p.frames.width, p.frames.height,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
    } catch (const std::exception& e) {
      // A frame that cannot be made (no OpenGL 3.3 from OSMesa, a run that fails) leaves the
      // studies' results alone: it is recorded and the next maneuver is tried
      std::fprintf(stderr, "camber run: frames: %s: not rendered: %s\n", name.c_str(), e.what());
      frames.push_back({{"maneuver", name}, {"error", e.what()}});
    }
  }
  return frames;
}

void registerRender(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "render", "Render the 3D scene of a run (or of the assembled model) off screen (OSMesa) to PNG");
  static Options o;
  cmd->add_option("input", o.input,
                  "PROJECT.json (runs one of its maneuvers at the project's values) or MODEL.json")
      ->type_name("FILE");
  cmd->add_option("--maneuver", o.maneuver,
                  "Project: the maneuver by name or 0-based index (default 0). Model: a maneuver file M.json "
                  "(without one: the model's \"run\" block for --time/--frames, else the model as assembled at t = 0)")
      ->type_name("NAME|INDEX|M.json");
  cmd->add_option("--time", o.time, "Render the run at this time [s] (default: the start of the run)")->type_name("T");
  cmd->add_option("--frames", o.frames,
                  "Render N frames evenly over the run, t0 to t_end: FILE-000.png ... FILE-<N-1>.png beside --out FILE.png")
      ->type_name("N");
  cmd->add_option("--size", o.size, "Image size in pixels, WxH, each 16..8192")->type_name("WxH")->capture_default_str();
  cmd->add_option("--camera", o.camera, "chase (behind, follows the bodywork) | side (from the right) | top | iso (front right)")
      ->type_name("CAMERA")
      ->capture_default_str();
  cmd->add_flag("--forces", o.forces, "Draw the tire forces as arrows at the contact points (the scale is printed)");
  cmd->add_option("--out", o.out, "The PNG file to write (required); with --frames the frames' name pattern")
      ->type_name("FILE.png");
  cmd->footer(
      "\nExamples:\n"
      "  camber render models/projects/quickstart.json --maneuver 0 --time 2 --out ss.png\n"
      "  camber render models/coach/coach.json --maneuver models/maneuvers/speed-bumps.json \\\n"
      "                --frames 10 --size 1280x720 --camera side --forces --out bumps.png\n"
      "                (writes bumps-000.png ... bumps-009.png)\n"
      "  camber render models/benchmarks/a02-four-bar-n2.json --camera side --out fourbar.png\n"
      "Each frame is framed on the bodies at its pose. Files are written atomically. Exit codes: 0 success,\n"
      "2 bad input (the option or file and what was expected), 3 numerical failure of the run (time, cause),\n"
      "1 other (no OpenGL 3.3 context from OSMesa). See docs/rendering.md.");
  cmd->callback([] { renderCommand(o); });
}

}  // namespace camber::app
