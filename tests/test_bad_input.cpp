// The bad-input catalogue (issue 10): models, maneuvers, .tir files, command lines and projects,
// each run through the real executable in a fresh folder. Every case must exit with its code
// (2 bad input, 3 numerical failure), print a message naming the file or option, the location
// and the expectation, and leave the folder as it was: no output created, no temporary left.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include <nlohmann/json.hpp>

#include "tests/cli_support.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using test::kSrc, test::kPendulum, test::kCoach, test::kSteer, test::kLane, test::kBumps, test::kTir, test::readJson, test::writeJson;


struct Case {
  std::string name;
  // Writes the case's inputs into `dir` and returns the command's arguments (DIR stands for it).
  std::function<std::string(const fs::path& dir)> setup;
  int code;
  std::vector<std::string> expect;  // substrings of the message
};

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// A case on a modified pendulum model (`edit` changes its document), checked by `camber check`.
Case modelCase(const std::string& name, std::function<void(Json&)> edit, std::vector<std::string> expect) {
  return {name,
          [edit](const fs::path& d) {
            Json j = readJson(kPendulum);
            edit(j);
            writeJson(d / "m.json", j);
            return "check " + (d / "m.json").string();
          },
          2, std::move(expect)};
}

// A case on a modified bumps or steer maneuver with the coach, run by `camber simulate`.
Case maneuverCase(const std::string& name, const std::string& base, std::function<void(Json&)> edit,
                  std::vector<std::string> expect) {
  return {name,
          [base, edit](const fs::path& d) {
            Json j = readJson(base);
            edit(j);
            writeJson(d / "man.json", j);
            return "simulate " + kCoach + " --maneuver " + (d / "man.json").string() + " --out " + (d / "out.csv").string();
          },
          2, std::move(expect)};
}

// A command line on the pendulum (simulate) with `extra` options.
Case cliCase(const std::string& name, const std::string& args, int code, std::vector<std::string> expect) {
  return {name, [args](const fs::path& d) {
            std::string a = args;
            for (size_t p; (p = a.find("DIR")) != std::string::npos;) a.replace(p, 3, d.string());
            return a;
          },
          code, std::move(expect)};
}

// A .tir file derived from the bundled one, evaluated by `camber tire`.
Case tirCase(const std::string& name, std::function<std::string(const std::string&)> edit, std::vector<std::string> expect) {
  return {name,
          [edit](const fs::path& d) {
            writeText(d / "t.tir", edit(test::readFile(kTir)));
            return "tire " + (d / "t.tir").string() + " --fz 30000 --alpha 0.05";
          },
          2, std::move(expect)};
}

// A project derived from a minimal valid one, run by `camber run` into DIR/out.
Json minimalProject() {
  return {{"format", "camber-project/1"},
          {"model", kCoach},
          {"maneuvers", {{{"file", kSteer}}}},
          {"design", {{"parameters", {"l0_f", "l0_r"}}}},
          {"studies", {{{"kind", "sweep"}, {"name", "map"}, {"points", 4}}}}};
}
Case projectCase(const std::string& name, std::function<void(Json&)> edit, std::vector<std::string> expect) {
  return {name,
          [edit](const fs::path& d) {
            Json j = minimalProject();
            edit(j);
            writeJson(d / "p.json", j);
            return "run " + (d / "p.json").string() + " --out " + (d / "out").string();
          },
          2, std::move(expect)};
}

std::string cutLines(const std::string& text, double share) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  const size_t keep = static_cast<size_t>(share * static_cast<double>(lines));
  size_t pos = 0;
  for (size_t k = 0; k < keep; ++k) pos = text.find('\n', pos) + 1;
  return text.substr(0, pos);
}

std::string replaceLine(const std::string& text, const std::string& key, const std::string& line) {
  const size_t a = text.find("\n" + key + " ");
  if (a == std::string::npos) return text;
  const size_t b = text.find('\n', a + 1);
  return text.substr(0, a + 1) + line + text.substr(b);
}

std::vector<Case> catalogue() {
  const std::string sim = "simulate " + kPendulum + " --out DIR/out.csv ";
  const std::string simT = sim + "--t-end 1 --dt-out 0.01 ";
  const std::string tire = "tire " + kTir + " ";
  const std::string eq = "equilibrium " + kCoach + " --maneuver " + kSteer + " ";
  const std::string sens = "sensitivity " + kPendulum + " --maneuver " + kSteer + " ";
  std::vector<Case> c = {
      // --- command lines -----------------------------------------------------------------------
      cliCase("curve derivatives without params",
              "kinematics " + kCoach + " --coordinate lower_arm_fl.angle --range -0.1:0.1 --tire fl --curve-derivatives-out c.csv",
              2, {"--curve-derivatives-out", "--params"}),
      cliCase("curve derivatives not csv",
              "kinematics " + kCoach + " --coordinate lower_arm_fl.angle --range -0.1:0.1 --tire fl --params hp_la_z "
              "--curve-derivatives-out c.txt",
              2, {"--curve-derivatives-out", ".csv"}),
      cliCase("t-end nan", sim + "--t-end nan --dt-out 0.01", 2, {"--t-end", "finite positive", "nan"}),
      cliCase("t-end negative", sim + "--t-end -1 --dt-out 0.01", 2, {"--t-end", "finite positive"}),
      cliCase("t-end inf", sim + "--t-end inf --dt-out 0.01", 2, {"--t-end", "finite positive"}),
      cliCase("dt-out nan", sim + "--t-end 1 --dt-out nan", 2, {"--dt-out", "finite positive"}),
      cliCase("dt-out zero", sim + "--t-end 1 --dt-out 0", 2, {"--dt-out", "finite positive"}),
      cliCase("dt-out too fine", sim + "--t-end 1 --dt-out 1e-300", 2, {"--dt-out", "samples", "larger output interval"}),
      cliCase("t-end text", sim + "--t-end soon --dt-out 0.01", 2, {"--t-end", "soon"}),
      cliCase("rtol negative", simT + "--rtol -1e-6", 2, {"--rtol", "finite positive"}),
      cliCase("atol nan", simT + "--atol nan", 2, {"--atol", "finite positive"}),
      cliCase("max-step negative", simT + "--max-step -1", 2, {"--max-step", ">= 0"}),
      cliCase("max-step nan", simT + "--max-step nan", 2, {"--max-step", ">= 0"}),
      cliCase("unknown flag", simT + "--frobnicate 3", 2, {"frobnicate"}),
      cliCase("missing --out", "simulate " + kPendulum + " --t-end 1 --dt-out 0.01", 2, {"--out", "required"}),
      cliCase("missing model file", "simulate DIR/nope.json --t-end 1 --dt-out 0.01 --out DIR/out.csv", 2, {"nope.json"}),
      cliCase("model is a folder", "check DIR", 2, {"model", "directory"}),
      cliCase("set inf", simT + "--set L=inf", 2, {"--set L=inf", "finite"}),
      cliCase("set unknown", simT + "--set nosuch=1", 2, {"nosuch"}),
      cliCase("set without value", simT + "--set L", 2, {"--set L", "NAME=VALUE"}),
      cliCase("set text", simT + "--set L=long", 2, {"--set L=long", "number"}),
      cliCase("no subcommand", "", 2, {"subcommand"}),
      cliCase("unknown subcommand", "fly", 2, {"subcommand is required"}),
      cliCase("tire fz nan", tire + "--fz nan", 2, {"--fz", "finite positive"}),
      cliCase("tire fz negative", tire + "--fz -100", 2, {"--fz", "finite positive"}),
      cliCase("tire alpha inf", tire + "--fz 30000 --alpha inf", 2, {"--alpha", "finite"}),
      cliCase("tire points 1", tire + "--fz 30000 --sweep alpha --points 1", 2, {"--points"}),
      cliCase("tire unknown sweep", tire + "--fz 30000 --sweep camber", 2, {"--sweep", "camber"}),
      cliCase("equilibrium max-hz negative", eq + "--max-hz -5", 2, {"--max-hz", "finite positive"}),
      cliCase("sensitivity unknown parameter", "sensitivity " + kCoach + " --maneuver " + kSteer + " --params nosuch --out DIR/s",
              2, {"nosuch"}),
      cliCase("sensitivity on a non-vehicle", sens + "--out DIR/s", 2, {"vehicle"}),
      // --- models --------------------------------------------------------------------------------
      {"invalid JSON", [](const fs::path& d) { writeText(d / "m.json", "{\"bodies\": [\n  {\"name\": }\n]}"); return "check " + (d / "m.json").string(); },
       2, {"m.json", "line 2", "invalid JSON"}},
      {"empty file", [](const fs::path& d) { writeText(d / "m.json", ""); return "check " + (d / "m.json").string(); }, 2, {"m.json", "invalid JSON"}},
      {"number overflow", [](const fs::path& d) {
         std::string t = Json(readJson(kPendulum)).dump(1);
         t.replace(t.find("\"mass\": 1.0"), 11, "\"mass\": 1e999");
         writeText(d / "m.json", t);
         return "check " + (d / "m.json").string();
       }, 2, {"m.json", "too large"}},
      {"duplicate key", [](const fs::path& d) {
         std::string t = Json(readJson(kPendulum)).dump(1);
         t.replace(t.find("\"mass\": 1.0"), 11, "\"mass\": 1.0, \"mass\": 2.0");
         writeText(d / "m.json", t);
         return "check " + (d / "m.json").string();
       }, 2, {"m.json", "/bodies/0/mass", "duplicate key"}},
      modelCase("top level array", [](Json& j) { j = Json::array(); }, {"m.json", "object"}),
      modelCase("negative mass", [](Json& j) { j["bodies"][0]["mass"] = -1; }, {"m.json", "/bodies/0/mass", "positive"}),
      modelCase("parametric axis on a spherical joint",
                [](Json& j) {
                  j["joints"][0]["type"] = "spherical";
                  j["joints"][0]["axis"] = {0, "0 * $L", 1};
                },
                {"m.json", "/joints/0/axis", "revolute and prismatic"}),
      modelCase("parametric axis on a cut joint",
                [](Json& j) {
                  Json cut = j["joints"][0];
                  cut["name"] = "again";
                  cut["cut"] = true;
                  cut["axis"] = {0, "0 * $L", 1};
                  j["joints"].push_back(cut);
                },
                {"m.json", "/joints/1/axis", "closes a loop"}),
      modelCase("unknown body key", [](Json& j) { j["bodies"][0]["colour"] = "red"; }, {"m.json", "/bodies/0", "colour"}),
      // Found by the fuzzer: the walk to ground met a parent (listed later) that no joint holds.
      modelCase("parent body without a joint", [](Json& j) {
        Json hanger = j["bodies"][0];
        hanger["name"] = "hanger";
        j["bodies"].push_back(hanger);
        j["joints"][0]["parent"] = "hanger";
      }, {"m.json", "/bodies/1", "hanger", "not connected"}),
      modelCase("unknown joint child", [](Json& j) { j["joints"][0]["child"] = "nobody"; }, {"m.json", "/joints/0/child", "nobody"}),
      modelCase("unknown joint type", [](Json& j) { j["joints"][0]["type"] = "hinge"; }, {"m.json", "/joints/0/type", "hinge"}),
      modelCase("parameter name escapes", [](Json& j) { j["parameters"]["x/../../escaped"] = {{"value", 1.0}}; },
                {"m.json", "x/../../escaped", "letters, digits"}),
      modelCase("body name with comma", [](Json& j) { j["bodies"][0]["name"] = "bob,2"; j["joints"][0]["child"] = "bob,2"; },
                {"m.json", "/bodies/0", "letters, digits"}),
      modelCase("body named ground", [](Json& j) { j["bodies"][0]["name"] = "ground"; }, {"m.json", "/bodies/0/name", "reserved"}),
      modelCase("no bodies", [](Json& j) { j["bodies"] = Json::array(); }, {"m.json", "/bodies", "at least one body"}),
      modelCase("unknown shape", [](Json& j) { j["bodies"][0]["shape"] = {{"type", "cone"}}; }, {"m.json", "/bodies/0/shape/type", "cone"}),
      modelCase("inertia of 5", [](Json& j) { j["bodies"][0]["inertia"] = {1, 1, 1, 0, 0}; }, {"m.json", "/bodies/0/inertia", "Ixx"}),
      modelCase("unknown parameter reference", [](Json& j) { j["bodies"][0]["com"][0] = "$Q"; }, {"m.json", "/bodies/0/com/0", "Q"}),
      modelCase("too many bodies", [](Json& j) {
                  const Json b = j["bodies"][0];
                  for (int i = 0; i < 1000; ++i) {
                    Json c = b;
                    c["name"] = "bob" + std::to_string(i);
                    j["bodies"].push_back(c);
                  }
                }, {"m.json", "/bodies", "at most 1000", "CAMBER_MAX_BODIES"}),
      modelCase("gravity of 2", [](Json& j) { j["gravity"] = {0, -9.81}; }, {"m.json", "/gravity"}),
      cliCase("coach negative stiffness", "check " + kCoach + " --set k_f=-1", 2, {"coach.json", "/forces/0/stiffness", "negative"}),
      cliCase("coach negative free length", "check " + kCoach + " --set l0_f=-0.1", 2, {"coach.json", "free_length", "positive"}),
      // --- maneuvers -----------------------------------------------------------------------------
      maneuverCase("unknown maneuver type", kBumps, [](Json& j) { j["type"] = "slalom"; }, {"man.json", "/type", "slalom"}),
      maneuverCase("bumps count 3e9", kBumps, [](Json& j) { j["bumps"]["count"] = 3e9; }, {"man.json", "/bumps/count", "whole number"}),
      maneuverCase("bumps count 1e12", kBumps, [](Json& j) { j["bumps"]["count"] = 1e12; }, {"man.json", "/bumps/count"}),
      maneuverCase("bumps count 1.5", kBumps, [](Json& j) { j["bumps"]["count"] = 1.5; }, {"man.json", "/bumps/count", "whole number"}),
      maneuverCase("bumps overlap", kBumps, [](Json& j) { j["bumps"]["spacing"] = 0.5; }, {"man.json", "/bumps/spacing", "overlap"}),
      maneuverCase("bumps negative speed", kBumps, [](Json& j) { j["speed"] = -8; }, {"man.json", "/speed", "negative"}),
      maneuverCase("steer run too short", kSteer, [](Json& j) { j["t_end"] = 3.0; }, {"man.json", "/t_end", "steady state"}),
      maneuverCase("steer t0 after the end", kSteer, [](Json& j) { j["steering"]["t0"] = 9.0; }, {"man.json", "/steering/t0"}),
      maneuverCase("maneuver unknown key", kSteer, [](Json& j) { j["wind"] = 3; }, {"man.json", "wind"}),
      maneuverCase("maneuver rtol text", kSteer, [](Json& j) { j["integrator"]["rtol"] = "fine"; }, {"man.json", "/integrator/rtol"}),
      maneuverCase("tire relaxation not a boolean", kSteer, [](Json& j) { j["tires"] = {{"relaxation", "on"}}; },
                   {"man.json", "/tires/relaxation", "true or false"}),
      maneuverCase("tires unknown key", kSteer, [](Json& j) { j["tires"] = {{"relaxation", true}, {"sigma", 0.5}}; },
                   {"man.json", "/tires", "sigma"}),
      maneuverCase("driver on a step steer", kSteer, [](Json& j) { j["driver"] = {{"gain", 1.0}}; },
                   {"man.json", "/driver", "lane_change"}),
      maneuverCase("lane change without a driver", kSteer,
                   [](Json& j) {
                     j["type"] = "lane_change";
                     j.erase("transient");
                     j.erase("steering");
                     j["t_end"] = 20;
                     j["path"] = {{"x_start", 20}, {"vehicle_width", 2.5}, {"vehicle_front", 6}, {"vehicle_rear", 6}};
                   },
                   {"man.json", "driver", "missing"}),
      maneuverCase("near point beyond the far one", kLane, [](Json& j) { j["driver"]["near_preview_time"] = 1.2; },
                   {"man.json", "/driver/near_preview_time", "shorter than preview_time"}),
      maneuverCase("near point without its gain", kLane, [](Json& j) { j["driver"].erase("near_gain"); },
                   {"man.json", "driver", "near_gain", "missing"}),
      maneuverCase("near gain negative", kLane, [](Json& j) { j["driver"]["near_gain"] = -1.0; },
                   {"man.json", "/driver/near_gain"}),
      maneuverCase("analysis on a step steer", kSteer, [](Json& j) { j["analysis"] = {{"ay_min", 0.5}}; },
                   {"man.json", "/analysis", "steady_state"}),
      maneuverCase("steady state without speed", kSteer,
                   [](Json& j) {
                     j["type"] = "steady_state";
                     j.erase("transient");
                     j["speed"] = 0;
                   },
                   {"man.json", "/speed", "positive"}),
      maneuverCase("steady state a_y window reversed", kSteer,
                   [](Json& j) {
                     j["type"] = "steady_state";
                     j.erase("transient");
                     j["analysis"] = {{"ay_min", 2.0}, {"ay_max", 1.0}};
                   },
                   {"man.json", "/analysis", "ay_min < ay_max"}),
      {"speed 1e308: numerical failure", [](const fs::path& d) {
         Json j = readJson(kSteer);
         j["speed"] = 1e308;
         writeJson(d / "man.json", j);
         return "simulate " + kCoach + " --maneuver " + (d / "man.json").string() + " --out " + (d / "out.csv").string();
       }, 3, {"numerical failure", "t = 0 s", "not finite"}},
      // --- .tir files ----------------------------------------------------------------------------
      tirCase("tir truncated 40 %", [](const std::string& t) { return cutLines(t, 0.4); }, {"t.tir", "missing"}),
      tirCase("tir truncated 70 %", [](const std::string& t) { return cutLines(t, 0.7); }, {"t.tir", "missing"}),
      tirCase("tir without FNOMIN", [](const std::string& t) { return replaceLine(t, "FNOMIN", "$ removed"); }, {"t.tir", "FNOMIN"}),
      tirCase("tir malformed number", [](const std::string& t) { return replaceLine(t, "PKX1", "PKX1 = 14.8x48"); },
              {"t.tir", "line", "malformed number"}),
      tirCase("tir MF 6.1", [](const std::string& t) { return "FITTYP = 61\n" + t; }, {"t.tir", "6.1"}),
      cliCase("tir missing", "tire DIR/none.tir --fz 30000", 2, {"none.tir"}),
      // --- projects ------------------------------------------------------------------------------
      projectCase("project format", [](Json& j) { j["format"] = "camber-project/9"; }, {"p.json", "/format", "camber-project/1"}),
      projectCase("project model missing", [](Json& j) { j["model"] = "nowhere.json"; }, {"p.json", "/model", "no such file"}),
      projectCase("project study kind", [](Json& j) { j["studies"][0]["kind"] = "guess"; }, {"p.json", "/studies/0/kind", "guess"}),
      projectCase("project study name path", [](Json& j) { j["studies"][0]["name"] = "../up"; }, {"p.json", "/studies/0/name"}),
      projectCase("project unknown design parameter", [](Json& j) { j["design"]["parameters"][1] = "nosuch"; },
                  {"p.json", "/design/parameters/1", "nosuch"}),
      projectCase("project negative points", [](Json& j) { j["studies"][0]["points"] = -3; }, {"p.json", "/studies/0/points"}),
      projectCase("project frames size", [](Json& j) { j["outputs"] = {{"frames", {{"count", 2}, {"size", {10, 10}}}}}; },
                  {"p.json", "/outputs/frames/size/0", "16"}),
      {"project duplicate key", [](const fs::path& d) {
         std::string t = minimalProject().dump(1);
         t.replace(t.find("\"format\""), 8, "\"name\": \"a\", \"name\": \"b\", \"format\"");
         writeText(d / "p.json", t);
         return "run " + (d / "p.json").string() + " --out " + (d / "out").string();
       }, 2, {"p.json", "/name", "duplicate key"}},
  };
  return c;
}

std::set<std::string> contents(const fs::path& d) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) out.insert(fs::relative(e.path(), d).string());
  return out;
}

TEST(BadInput, EveryCaseExitsWithItsCodeNamesTheProblemAndWritesNothing) {
  const std::vector<Case> cases = catalogue();
  EXPECT_GE(cases.size(), 60u);
  size_t i = 0;
  for (const Case& c : cases) {
    const fs::path d = fs::path(::testing::TempDir()) / ("camber-bad-input-" + std::to_string(i++));
    fs::remove_all(d);
    fs::create_directories(d);
    const std::string args = c.setup(d);
    const std::set<std::string> before = contents(d);
    const test::CliRun r = test::run(args);
    EXPECT_EQ(r.code, c.code) << c.name << "\n" << r.out;
    for (const std::string& e : c.expect) EXPECT_NE(r.out.find(e), std::string::npos) << c.name << ": no \"" << e << "\" in\n" << r.out;
    EXPECT_EQ(contents(d), before) << c.name << ": the folder changed";
    EXPECT_LT(r.out.size(), 2000u) << c.name << ": a message, not a dump";
  }
}

}  // namespace
}  // namespace camber
