// The headless command line as a user runs it: exit codes, messages, files written or kept.
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cstdio>
#include <sys/wait.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

const std::string kCamber = std::string(CAMBER_BINARY_DIR) + "/app/camber";
const std::string kModels = std::string(CAMBER_SOURCE_DIR) + "/models/benchmarks/";

struct CliRun {
  int code;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = kCamber + " " + args + " 2>&1";
  CliRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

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
  // Tolerances finer than the singular A02 configuration can be evaluated: the integrator
  // step collapses and the failure names the time and the cause.
  const std::string out = ::testing::TempDir() + "/never.csv";
  std::remove(out.c_str());
  const CliRun r = run("simulate " + kModels + "a02-four-bar-n2.json --t-end 10 --dt-out 0.1 --rtol 1e-12 --atol 1e-14 --out " + out);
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

}  // namespace
