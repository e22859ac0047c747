// The headless command line as a user runs it: exit codes, messages, files written or kept.
#include <gtest/gtest.h>

#include "tests/cli_support.hpp"

#include <array>
#include <algorithm>
#include <cstdio>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

using camber::test::kCamber;
const std::string kModels = std::string(CAMBER_SOURCE_DIR) + "/models/benchmarks/";

using camber::test::CliRun;
using camber::test::readFile;
using camber::test::run;

TEST(Cli, CheckReportsMobilityAndRedundancy) {
  const CliRun r = run("check " + kModels + "a04-bricard.json");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("degrees of freedom: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 redundant"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[cut: closes a loop]"), std::string::npos) << r.out;
}

TEST(Cli, SimulateWritesCsvWithDocumentedColumns) {
  const std::string out = ::testing::TempDir() + "/crank.csv";
  const CliRun r = run("simulate " + kModels + "slider-crank.json --t-end 0.5 --dt-out 0.1 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = readFile(out);
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"t,", "q.crank.angle", "qd.guide.s", "pos.slider.x", "energy.kinetic", "energy.potential",
                          "energy.total", "residual.position"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " missing in " << header;
  // 0, 0.1, ..., 0.5: six rows after the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
}

// The CSV's units sidecar names every column of the header, in order, each with its unit.
TEST(Cli, SimulateCsvHasAUnitsSidecar) {
  for (const char* model : {"slider-crank.json", "a01-pendulum.json", "a04-bricard.json"}) {
    const std::string out = ::testing::TempDir() + "/units-" + model + ".csv";
    const CliRun r = run("simulate " + kModels + model + " --t-end 0.2 --dt-out 0.1 --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string csv = readFile(out);
    std::stringstream header(csv.substr(0, csv.find('\n')));
    const nlohmann::json u = nlohmann::json::parse(readFile(out.substr(0, out.size() - 4) + ".units.json"));
    EXPECT_EQ(u["format"], "camber-units/1");
    size_t i = 0;
    for (std::string col; std::getline(header, col, ','); ++i) {
      ASSERT_LT(i, u["columns"].size()) << model;
      EXPECT_EQ(u["columns"][i]["name"], col) << model;
      EXPECT_FALSE(u["columns"][i]["unit"].get<std::string>().empty()) << col;
    }
    EXPECT_EQ(i, u["columns"].size()) << model;
    EXPECT_EQ(u["columns"][0]["unit"], "s");
  }
}

// Angles are radians: a slip angle that looks like degrees is warned about, and sweeps print
// full precision.
TEST(Cli, TireWarnsOnAnglesThatLookLikeDegrees) {
  const std::string tir = std::string(CAMBER_SOURCE_DIR) + "/assets/tires/truck_315-80R22.5_pac2002.tir";
  for (const char* a : {"5", "-2", "90"}) {
    const CliRun r = run("tire " + tir + " --fz 30000 --alpha " + a);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("angles are in radians"), std::string::npos) << a << ": " << r.out;
  }
  const CliRun ok = run("tire " + tir + " --fz 30000 --alpha 0.05");
  EXPECT_EQ(ok.out.find("warning"), std::string::npos) << ok.out;
  const CliRun sweep = run("tire " + tir + " --fz 30000 --sweep alpha --points 3");
  ASSERT_EQ(sweep.code, 0) << sweep.out;
  const std::string row = sweep.out.substr(sweep.out.find('\n') + 1, sweep.out.find('\n', sweep.out.find('\n') + 1));
  const std::string fy = row.substr(row.find(',', row.find(',') + 1) + 1);
  EXPECT_GE(fy.substr(0, fy.find(',')).size(), 15u) << row;  // 17 significant digits, not 6
}

// Initial values that the assembly cannot keep are named on stderr, not dropped silently.
TEST(Cli, CheckSaysWhichInitialValuesAssemblyChanged) {
  nlohmann::json j = nlohmann::json::parse(readFile(kModels + "a02-four-bar-n2.json"));
  for (auto& jt : j["joints"]) {
    if (jt["name"] == "pin0") jt["initial"] = {0.3};
    if (jt["name"] == "pin1") jt["initial"] = {0.5};
  }
  const std::string f = ::testing::TempDir() + "/fourbar-initial.json";
  std::ofstream(f) << j.dump(1);
  const CliRun r = run("check " + f);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("note: the initial value 0.3 of pin0.angle was changed to 0.5"), std::string::npos) << r.out;
  const CliRun plain = run("check " + kModels + "a02-four-bar-n2.json");
  EXPECT_EQ(plain.out.find("note:"), std::string::npos) << plain.out;
}

TEST(Cli, SimulateJsonAndParameterOverride) {
  const std::string out = ::testing::TempDir() + "/spring.json";
  const CliRun r = run("simulate " + kModels + "spring-mass.json --t-end 20 --dt-out 0.5 --set k=2000 --set c=100 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(readFile(out));
  for (const auto& ch : j["channels"])
    if (ch["name"] == "q.guide.s") {
      EXPECT_EQ(ch["unit"], "m");
      EXPECT_NEAR(ch["values"].back().get<double>(), -10 * 9.81 / 2000, 1e-5);
    }
}

TEST(Cli, BadModelFailsClearlyAndKeepsExistingOutput) {
  const std::string dir = ::testing::TempDir();
  const std::string model = dir + "/broken.json", out = dir + "/keep.csv";
  std::string text = readFile(kModels + "a01-pendulum.json");
  text.replace(text.find("\"mass\": 1.0"), 11, "\"mass\": -1.0");
  std::ofstream(model) << text;
  std::ofstream(out) << "previous results\n";
  const CliRun r = run("simulate " + model + " --t-end 1 --dt-out 0.1 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("broken.json: /bodies/0/mass: mass must be positive"), std::string::npos) << r.out;
  EXPECT_EQ(readFile(out), "previous results\n");
}

TEST(Cli, UnknownParameterAndBadOutputName) {
  CliRun r = run("simulate " + kModels + "spring-mass.json --t-end 1 --dt-out 0.1 --set kk=1 --out /tmp/x.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown parameter \"kk\""), std::string::npos) << r.out;
  r = run("simulate " + kModels + "spring-mass.json --t-end 1 --dt-out 0.1 --out /tmp/x.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(".csv or .json"), std::string::npos) << r.out;
}

TEST(Cli, NumericalFailureReportsTime) {
  // Tolerances finer than double precision can meet: the integrator gives up, and the failure
  // names the time and the cause.
  const std::string out = ::testing::TempDir() + "/never.csv";
  std::remove(out.c_str());
  const CliRun r = run("simulate " + kModels + "a01-pendulum.json --t-end 10 --dt-out 0.1 --rtol 1e-30 --atol 1e-30 --out " + out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("at t = "), std::string::npos) << r.out;
  EXPECT_FALSE(std::ifstream(out).good()) << "no partial output may be written";
}

}  // namespace

namespace {

TEST(Cli, TireCommandPrintsForcesAndSweeps) {
  const std::string tir = std::string(CAMBER_SOURCE_DIR) + "/assets/tires/truck_315-80R22.5_pac2002.tir";
  CliRun r = run("tire " + tir + " --fz 35000 --alpha 0.05");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["Fz_N"].get<double>(), 35000, 1e-9);
  EXPECT_LT(j["Fy_N"].get<double>(), -5000);  // positive slip angle: negative lateral force (W axes)
  r = run("tire " + tir + " --fz 35000 --sweep kappa --points 11");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 12);
}

TEST(Cli, BadManeuverIsRejected) {
  const std::string dir = ::testing::TempDir();
  const std::string man = dir + "/neg.json";
  std::ofstream(man) << R"({"type": "straight", "speed": -3, "t_end": 2})";
  const CliRun r = run("simulate " + std::string(CAMBER_SOURCE_DIR) + "/models/examples/rigid-vehicle.json --maneuver " +
                       man + " --out " + dir + "/m.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("neg.json: /speed: speed must not be negative"), std::string::npos) << r.out;
}

// A short step steer of the coach (the steering ramp at 0.2 s, 2.2 s of steady running).
std::string shortStepSteer(const std::string& dir) {
  const std::string man = dir + "/short-steer.json";
  std::ofstream(man) << R"({"name": "short step steer", "type": "step_steer", "speed": 22.22, "t_end": 2.4,
    "dt_out": 0.02, "steering": {"t0": 0.2, "rate": 0.4, "amplitude": 0.08}, "transient": {"t0": 0.2, "t1": 1.2},
    "integrator": {"rtol": 1e-5, "atol": 1e-6}})";
  return man;
}

TEST(Cli, SensitivityWritesHistoriesAndRanking) {
  const std::string dir = ::testing::TempDir() + "/sens_out";
  const CliRun r = run("sensitivity " + std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json --maneuver " +
                       shortStepSteer(::testing::TempDir()) + " --params l0_f,k_stab_f,c1_f --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("l0_f"), std::string::npos) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(readFile(dir + "/ranking.json"));
  ASSERT_EQ(doc["ranking"].size(), 3u);
  EXPECT_EQ(doc["ranking"][0]["parameter"], "l0_f");  // the free length acts most, as in the paper
  for (size_t i = 1; i < 3; ++i)
    EXPECT_GE(doc["ranking"][i - 1]["max_abs_normalised_sensitivity"].get<double>(),
              doc["ranking"][i]["max_abs_normalised_sensitivity"].get<double>());
  EXPECT_EQ(doc["units"]["dq.chassis.z/dk_stab_f"], "m/(N m/rad)");
  const std::string csv = readFile(dir + "/d_l0_f.csv");
  EXPECT_EQ(csv.rfind("t,dq.", 0), 0u);
  EXPECT_NE(csv.find("dvehicle.ay/dl0_f"), std::string::npos);
  EXPECT_NE(readFile(dir + "/states.csv").find("vehicle.ay"), std::string::npos);
}

TEST(Cli, EvaluatePrintsObjectiveConstraintsAndGradients) {
  const std::string coach = std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json";
  const std::string man = shortStepSteer(::testing::TempDir());
  const CliRun plain = run("evaluate " + coach + " --maneuver " + man);
  ASSERT_EQ(plain.code, 0) << plain.out;
  const nlohmann::json a = nlohmann::json::parse(plain.out);
  EXPECT_EQ(a["objective"]["name"], "handling");
  EXPECT_LT(a["objective"]["value"].get<double>(), 0.0);
  EXPECT_FALSE(a["objective"].contains("gradient"));
  const CliRun g = run("evaluate " + coach + " --maneuver " + man + " --gradient --params l0_f --set k_f=600000");
  ASSERT_EQ(g.code, 0) << g.out;
  const nlohmann::json b = nlohmann::json::parse(g.out);
  const double raw = b["objective"]["gradient"]["l0_f"].get<double>();
  EXPECT_NEAR(b["objective"]["gradient_normalised"]["l0_f"].get<double>(), raw * 0.2344, 1e-9 * std::abs(raw));
  EXPECT_EQ(b["constraints"].size(), 2u);
  const CliRun bad = run("evaluate " + coach + " --maneuver " + man + " --gradient --params nope");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("unknown parameter \"nope\""), std::string::npos) << bad.out;
}

}  // namespace

using camber::test::shell;

// The headless commands start without the heavy libraries (app/modules.hpp): the dynamic loader's
// own list of what it loads (LD_DEBUG=libs) for a simulation has the engine's libraries and none
// of OSMesa, LLVM, Qt or Open MPI; `render` loads them through libcamber-offscreen.so (and only a
// process that mpirun started loads libcamber-mpi.so: Batch.MpiRanksGiveTheNumbersOfOneProcess).
TEST(Cli, SimulateLoadsNeitherOsmesaQtNorMpi) {
  const std::string out = testing::TempDir() + "/modules-sim.csv";
  const CliRun sim = shell("LD_DEBUG=libs " + kCamber + " simulate " + kModels + "a01-pendulum.json --t-end 0.1 --dt-out 0.05 --out " + out);
  ASSERT_EQ(sim.code, 0) << sim.out;
  EXPECT_NE(sim.out.find("libsundials_cvodes"), std::string::npos) << "LD_DEBUG output missing:\n" << sim.out.substr(0, 2000);
  for (const char* lib : {"libOSMesa", "libLLVM", "libQt6", "libcamber-offscreen", "libcamber-report", "libmpi", "libopen-pal",
                          "libcamber-mpi"})
    EXPECT_EQ(sim.out.find(lib), std::string::npos) << lib << " was loaded by camber simulate";
  const CliRun ren = shell("LD_DEBUG=libs " + kCamber + " render " + kModels + "a01-pendulum.json --size 32x32 --out " +
                           testing::TempDir() + "/modules-render.png");
  ASSERT_EQ(ren.code, 0) << ren.out.substr(ren.out.size() > 3000 ? ren.out.size() - 3000 : 0);
  EXPECT_NE(ren.out.find("libcamber-offscreen.so"), std::string::npos);
  EXPECT_NE(ren.out.find("libOSMesa"), std::string::npos);
}

// An executable without its modules (copied elsewhere) still simulates, and says which module it
// cannot find, and where it looked, when asked to render.
TEST(Cli, MissingModuleIsAClearError) {
  std::filesystem::path tmp = std::filesystem::path(testing::TempDir()) / "camber-alone";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const std::string dir = std::filesystem::canonical(tmp).string();  // as /proc/self/exe names it
  std::filesystem::copy_file(kCamber, dir + "/camber");
  const CliRun sim = shell(dir + "/camber simulate " + kModels + "a01-pendulum.json --t-end 0.1 --dt-out 0.05 --out " + dir + "/s.csv");
  EXPECT_EQ(sim.code, 0) << sim.out;
  const CliRun ren = shell(dir + "/camber render " + kModels + "a01-pendulum.json --size 32x32 --out " + dir + "/r.png");
  EXPECT_EQ(ren.code, 1) << ren.out;
  EXPECT_NE(ren.out.find("libcamber-offscreen.so"), std::string::npos) << ren.out;
  EXPECT_NE(ren.out.find(dir + "/libcamber-offscreen.so: not there"), std::string::npos) << ren.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.png"));
  std::filesystem::remove_all(dir);
}
