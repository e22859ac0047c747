// The exit-code contract of the README, subcommand by subcommand: 0 success (and its output file
// is there), 2 bad input (the message names the file or the option and what was expected),
// 3 numerical failure (the message gives the simulated time and the cause, and names the run).
// Each subcommand is driven to every code it can give; the catalogue of tests/test_bad_input.cpp
// covers the many ways of reaching 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "tests/cli_support.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using test::kSrc, test::kPendulum, test::kCoach, test::kSteer, test::kBumps, test::kTir, test::readJson, test::writeJson;


struct Row {
  std::string command;  // the subcommand (for the coverage check)
  std::string args;     // DIR stands for the case's folder
  int code;
  std::vector<std::string> expect;  // substrings of the output
  std::string output;               // a file (relative to DIR) that must exist after a success
};

class ExitCodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / "camber-exit-codes";
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bench-ok");
    fs::create_directories(dir_ / "bench-fail");
    // A maneuver at 1e308 m/s: finite, but no equilibrium or state of the model is.
    Json fast = readJson(kSteer);
    fast["speed"] = 1e308;
    writeJson(dir_ / "fast.json", fast);
    // Benchmark folders for `study`: one mechanism that runs, one whose tolerances are finer than
    // double precision can meet (the integrator gives up).
    fs::copy_file(kSrc + "/models/benchmarks/spring-mass.json", dir_ / "bench-ok/spring-mass.json");
    Json tight = readJson(kPendulum);
    tight["run"]["rtol"] = 1e-30;
    tight["run"]["atol"] = 1e-30;
    writeJson(dir_ / "bench-fail/pendulum-tight.json", tight);
    const Json project = {{"format", "camber-project/1"},
                          {"model", kCoach},
                          {"maneuvers", {{{"file", kSteer}}}},
                          {"design", {{"parameters", {"l0_f", "l0_r"}}}},
                          {"studies", {{{"kind", "sweep"}, {"name", "map"}, {"points", 2}}}}};
    writeJson(dir_ / "project.json", project);
    Json failing = project;
    failing["maneuvers"] = {{{"file", (dir_ / "fast.json").string()}}};
    writeJson(dir_ / "failing-project.json", failing);
  }
  static fs::path dir_;
};
fs::path ExitCodes::dir_;

std::vector<Row> rows() {
  const std::string coachSteer = kCoach + " --maneuver " + kSteer;
  const std::string coachFast = kCoach + " --maneuver DIR/fast.json";
  return {
      {"check", "check " + kPendulum, 0, {"degrees of freedom: 1"}, ""},
      {"check", "check DIR/none.json", 2, {"none.json"}, ""},
      {"simulate", "simulate " + kPendulum + " --t-end 1 --dt-out 0.1 --out DIR/sim.csv", 0, {"steps"}, "sim.csv"},
      {"simulate", "simulate " + kPendulum + " --t-end 1 --dt-out 0 --out DIR/sim2.csv", 2, {"--dt-out", "positive"}, ""},
      {"simulate", "simulate " + kPendulum + " --t-end 1 --dt-out 0.01 --rtol 1e-30 --atol 1e-30 --out DIR/sim3.csv", 3,
       {"numerical failure at t = ", "too much accuracy"}, ""},
      {"study", "study --coach '' --project '' --benchmarks DIR/bench-ok", 0, {"spring-mass"}, ""},
      {"study", "study --coach DIR/none.json --project '' --benchmarks ''", 2, {"none.json"}, ""},
      {"study", "study --coach '' --project '' --benchmarks DIR/bench-fail", 3,
       {"numerical failure at t = ", "pendulum-tight.json", "too much accuracy"}, ""},
      {"equilibrium", "equilibrium " + coachSteer, 0, {"axle at x", "Hz"}, ""},
      {"equilibrium", "equilibrium " + kCoach, 2, {"--maneuver"}, ""},
      {"equilibrium", "equilibrium " + coachFast, 3, {"numerical failure at t = 0 s", "not finite"}, ""},
      {"sensitivity", "sensitivity " + coachSteer + " --params k_f --out DIR/sens", 0, {"k_f"}, "sens/ranking.json"},
      {"sensitivity", "sensitivity " + coachSteer + " --params no_such --out DIR/sens2", 2, {"no_such"}, ""},
      {"sensitivity", "sensitivity " + coachFast + " --params k_f --out DIR/sens3", 3, {"numerical failure", "not finite"}, ""},
      {"evaluate", "evaluate " + coachSteer, 0, {"m/s"}, ""},
      {"evaluate", "evaluate " + coachSteer + " --set no_such=1", 2, {"no_such"}, ""},
      {"evaluate", "evaluate " + coachFast, 3, {"numerical failure", "not finite"}, ""},
      {"fd-study", "fd-study " + coachSteer + " --t-end 1.5 --params k_f --steps 1e-3 --channel q.chassis.roll --out DIR/fd.csv", 0,
       {"k_f"}, "fd.csv"},
      {"fd-study", "fd-study " + coachSteer + " --params k_f --steps 1e-3,abc --out DIR/fd2.csv", 2, {"--steps", "abc"}, ""},
      {"fd-study", "fd-study " + coachFast + " --params k_f --steps 1e-3 --out DIR/fd3.csv", 3, {"numerical failure", "not finite"}, ""},
      {"tire", "tire " + kTir + " --fz 30000 --alpha 0.05", 0, {"Fy_N"}, ""},
      {"tire", "tire " + kTir + " --fz -100", 2, {"--fz", "positive"}, ""},
      // Finite inputs outside the range the formulas can be evaluated in are bad input (2), named.
      {"tire", "tire " + kTir + " --fz 30000 --vx 1e308", 2, {"--vx 1e+308", "not finite"}, ""},
      {"run", "run DIR/project.json --out DIR/run --no-report", 0, {"map"}, "run/results.json"},
      {"run", "run DIR/none.json --out DIR/run2", 2, {"none.json"}, ""},
      {"run", "run DIR/failing-project.json --out DIR/run3 --no-report", 3, {"numerical failure", "initial design failed"}, ""},
      {"render", "render " + kPendulum + " --size 64x48 --out DIR/frame.png", 0, {""}, "frame.png"},
      {"render", "render " + kPendulum + " --size 0x48 --out DIR/frame2.png", 2, {"--size"}, ""},
      {"render", "render " + coachFast + " --size 64x48 --out DIR/frame3.png", 3, {"numerical failure", "not finite"}, ""},
      // The desktop application is another program (camber-gui); `camber gui` checks its project first.
      {"gui", "gui DIR/none.json", 2, {"none.json"}, ""},
  };
}

TEST_F(ExitCodes, EverySubcommandGivesTheDocumentedCodeAndMessage) {
  std::set<std::string> covered;
  for (const Row& r : rows()) {
    std::string args = r.args;
    for (size_t p; (p = args.find("DIR")) != std::string::npos;) args.replace(p, 3, dir_.string());
    const test::CliRun run = test::run(args);
    EXPECT_EQ(run.code, r.code) << "camber " << args << "\n" << run.out;
    for (const std::string& e : r.expect)
      EXPECT_NE(run.out.find(e), std::string::npos) << "camber " << args << ": no \"" << e << "\" in\n" << run.out;
    if (!r.output.empty()) {
      EXPECT_TRUE(fs::exists(dir_ / r.output)) << "camber " << args << ": no " << r.output;
    }
    if (r.code == 2) {
      EXPECT_NE(run.out.find("camber: error: "), std::string::npos) << "camber " << args << "\n" << run.out;
    }
    if (r.code == 3) {
      EXPECT_NE(run.out.find("camber: numerical failure at t = "), std::string::npos) << "camber " << args;
    }
    covered.insert(r.command + "/" + std::to_string(r.code));
  }
  // Every subcommand of `camber --help` has its success (but gui, which needs a display) and its
  // bad input; every one that integrates has its numerical failure.
  const std::string help = test::run("--help").out;
  for (const char* c : {"check", "simulate", "study", "equilibrium", "sensitivity", "evaluate", "fd-study", "tire", "run",
                        "render", "gui"}) {
    EXPECT_NE(help.find(std::string("  ") + c), std::string::npos) << c << " is not in camber --help";
    if (std::string(c) != "gui") {
      EXPECT_TRUE(covered.count(std::string(c) + "/0")) << c;
    }
    EXPECT_TRUE(covered.count(std::string(c) + "/2")) << c;
  }
  for (const char* c : {"simulate", "study", "equilibrium", "sensitivity", "evaluate", "fd-study", "run", "render"})
    EXPECT_TRUE(covered.count(std::string(c) + "/3")) << c;
}

TEST_F(ExitCodes, HelpIsSuccessAndAnUnknownSubcommandIsBadInput) {
  EXPECT_EQ(test::run("--help").code, 0);
  EXPECT_EQ(test::run("simulate --help").code, 0);
  const test::CliRun r = test::run("simulat x.json");
  EXPECT_EQ(r.code, 2) << r.out;
  const test::CliRun none = test::run("");
  EXPECT_EQ(none.code, 2) << none.out;
}

}  // namespace
}  // namespace camber
