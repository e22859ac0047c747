// Project files (docs/projects.md): the bundled projects load, and every bad input is refused
// with the file, the JSON pointer and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/project/project.hpp"
#include "engine/study/runner.hpp"

namespace camber {
namespace {

const std::string kProjects = std::string(CAMBER_SOURCE_DIR) + "/models/projects/";
const std::string kCoach = std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json";
const std::string kSteer = std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json";

nlohmann::json minimal() {
  return {{"format", "camber-project/1"},
          {"model", kCoach},
          {"maneuvers", {{{"file", kSteer}}}},
          {"design", {{"parameters", {"l0_f", "l0_r"}}}},
          {"studies", {{{"kind", "sweep"}, {"points", 4}}}}};
}

// A file of the running test's own (ctest runs tests in parallel processes that share TempDir:
// two tests writing one p.json read each other's half-written file).
std::string write(const nlohmann::json& j, const std::string& name = "") {
  const std::string own = std::string("camber-project-") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json";
  const std::string path = ::testing::TempDir() + "/" + (name.empty() ? own : name);
  std::ofstream(path) << j.dump(1);
  return path;
}

// Loading `j` fails with a message holding every one of `parts`.
void expectRefused(const nlohmann::json& j, std::initializer_list<const char*> parts) {
  const std::string path = write(j);
  try {
    loadProject(path);
    ADD_FAILURE() << "accepted: " << j.dump();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

TEST(Project, BundledProjectsLoad) {
  for (const auto& f : std::filesystem::directory_iterator(kProjects)) {
    if (f.path().extension() != ".json") continue;
    const Project p = loadProject(f.path().string());
    EXPECT_FALSE(p.studies.empty()) << f.path();
    EXPECT_EQ(p.hash.rfind("fnv1a64:", 0), 0u);
  }
  const Project p = loadProject(kProjects + "paper-2-parameters.json");
  EXPECT_EQ(p.design.names, (std::vector<std::string>{"l0_f", "l0_r"}));
  EXPECT_EQ(p.maneuvers.size(), 2u);
  EXPECT_EQ(p.maneuvers[0].objective, "handling");
  EXPECT_EQ(p.maneuvers[1].objective, "comfort");
  const Project s = loadProject(kProjects + "coach-screened.json");
  EXPECT_EQ(s.design.from_ranking, 6);
}

TEST(Project, DesignBoundsFollowTheNormalisationOfEq14) {
  const Project p = loadProject(write(minimal()));
  const Model m = loadModel(p.model_file);
  const auto vars = designVariables(p, m, p.design.names);
  ASSERT_EQ(vars.size(), 2u);
  EXPECT_NEAR(vars[0].lower, 0.5 * 0.2344, 1e-15);
  EXPECT_NEAR(vars[0].upper, 1.5 * 0.2344, 1e-15);
  EXPECT_NEAR(vars[0].toX(vars[0].initial), 0.5, 1e-15);
  EXPECT_NEAR(vars[0].toB(vars[0].toX(0.3)), 0.3, 1e-15);
  nlohmann::json j = minimal();
  j["design"]["bounds"] = {{"l0_f", {0.2, 0.3}}};
  const Project q = loadProject(write(j));
  const auto v2 = designVariables(q, m, q.design.names);
  EXPECT_EQ(v2[0].lower, 0.2);
  EXPECT_EQ(v2[0].upper, 0.3);
  // An initial value outside explicit bounds is refused by name.
  j["design"]["bounds"] = {{"l0_f", {0.3, 0.4}}};
  const Project r = loadProject(write(j));
  EXPECT_THROW(designVariables(r, m, r.design.names), InputError);
}

TEST(Project, InlineManeuversAndRelativePathsWork) {
  const std::string dir = ::testing::TempDir() + "/camber-proj";
  std::filesystem::create_directories(dir);
  nlohmann::json j = minimal();
  j["model"] = std::filesystem::relative(kCoach, dir).string();  // relative to the project file
  std::ifstream in(kSteer);
  j["maneuvers"] = {{{"inline", nlohmann::json::parse(in)}}};
  std::ofstream(dir + "/p.json") << j.dump();
  const Project p = loadProject(dir + "/p.json");
  EXPECT_EQ(p.maneuvers[0].maneuver.kind, Maneuver::Kind::StepSteer);
  EXPECT_NE(p.maneuvers[0].source.find("#/maneuvers/0/inline"), std::string::npos);
  // An error inside an inline maneuver names its pointer in the project.
  j["maneuvers"][0]["inline"]["speed"] = "fast";
  std::ofstream(dir + "/p.json") << j.dump();
  try {
    loadProject(dir + "/p.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/maneuvers/0/inline/speed"), std::string::npos) << e.what();
  }
}

TEST(Project, BadInputsAreRefusedWithPointerAndExpectation) {
  nlohmann::json j;
  j = minimal(); j.erase("format");                       expectRefused(j, {"missing required member \"format\""});
  j = minimal(); j["format"] = "camber-project/9";        expectRefused(j, {"/format", "camber-project/1"});
  j = minimal(); j["colour"] = 1;                         expectRefused(j, {"/colour", "unknown member"});
  j = minimal(); j["model"] = "nowhere.json";             expectRefused(j, {"/model", "no such file"});
  j = minimal(); j["set"] = {{"no_such", 1.0}};           expectRefused(j, {"/set/no_such", "unknown parameter"});
  j = minimal(); j["set"] = {{"k_f", "stiff"}};           expectRefused(j, {"/set/k_f", "expected a number"});
  j = minimal(); j["maneuvers"] = nlohmann::json::array(); expectRefused(j, {"/maneuvers", "at least one maneuver"});
  j = minimal(); j["maneuvers"][0] = {{"file", kSteer}, {"objective", "comfort"}};
  expectRefused(j, {"/maneuvers/0/objective", "handling"});
  j = minimal(); j["maneuvers"][0] = nlohmann::json::object(); expectRefused(j, {"/maneuvers/0", "either \"file\""});
  j = minimal(); j["design"]["parameters"] = {"l0_f", "wheelbase"}; expectRefused(j, {"/design/parameters/1", "unknown parameter"});
  j = minimal(); j["design"]["parameters"] = {"l0_f", "l0_f"}; expectRefused(j, {"/design/parameters/1", "twice"});
  j = minimal(); j["design"] = {{"from_ranking", 3}, {"parameters", {"l0_f"}}}; expectRefused(j, {"/design", "either"});
  j = minimal(); j["design"] = {{"from_ranking", 2.5}};  expectRefused(j, {"/design/from_ranking", "whole number"});
  j = minimal(); j["design"]["bounds"] = {{"l0_f", {0.3, 0.2}}}; expectRefused(j, {"/design/bounds/l0_f", "lower < upper"});
  j = minimal(); j["design"]["default_bounds"] = {1.2, 1.5}; expectRefused(j, {"/design/default_bounds", "lower < 1 < upper"});
  j = minimal(); j["design"]["fixed"] = {{"l0_f", 0.2}}; expectRefused(j, {"/design/fixed/l0_f", "design parameter"});
  j = minimal(); j["constraints"] = {{"grip_limit", -1}}; expectRefused(j, {"/constraints/grip_limit", "positive"});
  j = minimal(); j["constraints"] = {{"use", {"grip", "traction"}}}; expectRefused(j, {"/constraints/use/1", "grip, contact"});
  j = minimal(); j["normalisation"] = "utopia";          expectRefused(j, {"/normalisation", "initial, none"});
  j = minimal(); j["studies"] = nlohmann::json::array(); expectRefused(j, {"/studies", "at least one study"});
  j = minimal(); j["studies"][0] = {{"kind", "anneal"}}; expectRefused(j, {"/studies/0/kind", "sweep"});
  j = minimal(); j["studies"][0] = {{"kind", "sweep"}, {"points", 0}}; expectRefused(j, {"/studies/0/points", "whole number from 1"});
  j = minimal(); j["studies"][0] = {{"kind", "sweep"}, {"sample", "random"}}; expectRefused(j, {"/studies/0/sample", "sobol"});
  j = minimal(); j["studies"][0] = {{"kind", "sweep"}, {"name", "../x"}}; expectRefused(j, {"/studies/0/name", "letters, digits"});
  j = minimal(); j["studies"] = {{{"kind", "sweep"}}, {{"kind", "sweep"}}}; expectRefused(j, {"/studies/1", "two studies"});
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"algorithm", "NEWTON"}}; expectRefused(j, {"/studies/0/algorithm", "SLSQP"});
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"algorithm", "COBYLA"}, {"gradients", "exact"}};
  expectRefused(j, {"/studies/0/gradients", "derivative-free"});
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"mode", "weighted"}, {"weights", {1, 2}}};
  expectRefused(j, {"/studies/0/weights", "expected 1 numbers"});  // one maneuver: one weight
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"start", {0.5}}}; expectRefused(j, {"/studies/0/start", "expected 2"});
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"start", {0.5, 1.5}}}; expectRefused(j, {"/studies/0/start/1", "[0, 1]"});
  j = minimal(); j["studies"][0] = {{"kind", "optimize"}, {"fd_step", 0.5}, {"gradients", "forward-difference"}};
  expectRefused(j, {"/studies/0/fd_step", "not a derivative"});
  j = minimal(); j["studies"][0] = {{"kind", "pareto"}}; expectRefused(j, {"/studies/0", "exactly two objectives"});
  j = minimal(); j["studies"][0] = {{"kind", "sweep"}, {"starts", 3}}; expectRefused(j, {"/studies/0/starts", "unknown member"});
  j = minimal(); j["studies"][0] = {{"kind", "multistart"}, {"global", "MLSL"}}; expectRefused(j, {"/studies/0/global", "ISRES"});
  j = minimal(); j["outputs"] = {{"figures", "yes"}};   expectRefused(j, {"/outputs/figures", "true or false"});
  j = minimal(); j["studies"][0] = {{"kind", "sensitivity"}, {"rank_by", "channels"}};
  expectRefused(j, {"/studies/0/rank_by", "coordinates"});
  j = minimal(); j["studies"][0] = {{"kind", "sensitivity"}, {"rank_by", nlohmann::json::array()}};
  expectRefused(j, {"/studies/0/rank_by", "non-empty list"});
  j = minimal(); j["studies"][0] = {{"kind", "sensitivity"}, {"rank_by", {"vehicle.cg.ay", ""}}};
  expectRefused(j, {"/studies/0/rank_by/1", "channel name or pattern"});
  j = minimal(); j["studies"][0] = {{"kind", "sensitivity"}, {"measure", "delta"}};
  expectRefused(j, {"/studies/0/measure", "raw, change"});
  j = minimal(); j["studies"][0] = {{"kind", "sweep"}, {"rank_by", {"vehicle.ay"}}};
  expectRefused(j, {"/studies/0/rank_by", "unknown member"});
}

// A sensitivity study's ranking on chosen channels, by the change from t = 0: parsed, and a
// pattern that matches no channel of the run is refused at the study with the project's pointer.
TEST(Project, SensitivityStudyRanksOnChosenChannels) {
  nlohmann::json j = minimal();
  j["studies"][0] = {{"kind", "sensitivity"}, {"rank_by", {"vehicle.cg.ay", "tire.*.fz"}}, {"measure", "change"}};
  const Project p = loadProject(write(j));
  ASSERT_EQ(p.studies.size(), 1u);
  EXPECT_EQ(p.studies[0].rank_by, (std::vector<std::string>{"vehicle.cg.ay", "tire.*.fz"}));
  EXPECT_EQ(p.studies[0].measure, "change");
  j["studies"][0]["measure"] = "raw";
  j["studies"][0]["rank_by"] = "coordinates";
  const Project q = loadProject(write(j));
  EXPECT_TRUE(q.studies[0].rank_by.empty());
  EXPECT_EQ(q.studies[0].measure, "raw");
}

TEST(Project, NumberTooLargeForADoubleIsAnInputError) {
  const std::string path = ::testing::TempDir() + "/huge.json";
  std::ofstream(path) << R"({"format": "camber-project/1", "set": {"k_f": 1e999}})";
  try {
    loadProject(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
  }
}

TEST(Project, NotJsonIsRefusedWithLineAndColumn) {
  const std::string path = ::testing::TempDir() + "/broken.json";
  std::ofstream(path) << "{\n  \"format\": \"camber-project/1\",\n  \"model\": \n}";
  try {
    loadProject(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace camber
