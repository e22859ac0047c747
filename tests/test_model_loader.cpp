// Model-file validation: every bad input gives an InputError naming the file, the JSON pointer
// and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/multibody/partition.hpp"

namespace camber {
namespace {

using nlohmann::json;

json pendulum() {
  return json::parse(R"({
    "name": "p", "units": "SI", "gravity": [0, -9.81, 0],
    "parameters": {"m": {"value": 1.0, "unit": "kg"}},
    "bodies": [{"name": "bob", "mass": "$m", "com": [1, 0, 0], "inertia": [0.01, 0.01, 0.01, 0, 0, 0]}],
    "joints": [{"name": "pivot", "type": "revolute", "parent": "ground", "child": "bob",
                "point": [0, 0, 0], "axis": [0, 0, 1]}]
  })");
}

// Expect an InputError whose message contains every fragment.
void expectError(const json& doc, std::initializer_list<std::string> fragments) {
  try {
    buildModel(doc, "model.json");
    ADD_FAILURE() << "no error for " << doc.dump();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("model.json"), std::string::npos) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "missing '" << f << "' in: " << msg;
  }
}

// Parameter expressions and hardpoints (tests/data/models/hardpoint-pendulum.json): bad ones name
// the file, the JSON pointer, the character position and what was expected.
TEST(ModelLoader, BadExpressionsNameTheirPointerAndPosition) {
  std::ifstream in(std::string(CAMBER_SOURCE_DIR) + "/tests/data/models/hardpoint-pendulum.json");
  const json good = json::parse(in);
  EXPECT_NO_THROW(buildModel(good, "model.json"));
  json d = good;
  d["joints"][0]["point"][0] = "$px + $nope";
  expectError(d, {"/joints/0/point/0", "at character 7", "unknown parameter \"nope\""});
  d = good;
  d["bodies"][0]["mass"] = "2 *";
  expectError(d, {"/bodies/0/mass", "\"2 *\"", "found the end of the expression"});
  d = good;
  d["bodies"][0]["mass"] = "sqrt(-$half)";
  expectError(d, {"/bodies/0/mass", "no finite value"});
  d = good;
  d["joints"][0]["point"][1] = true;
  expectError(d, {"/joints/0/point/1", "expected a number, a parameter reference"});
}

// A point given relative to a body's centre of mass follows the body's position parameters.
TEST(ModelLoader, PointsRelativeToABodyFollowItsParameters) {
  json d = pendulum();
  d["parameters"]["bx"] = json::parse(R"({"value": 1.0, "unit": "m"})");
  d["bodies"][0]["com"] = json::parse(R"(["$bx", 0, 0])");
  d["forces"] = json::parse(R"([{"name": "s", "type": "spring_damper", "body_a": "ground", "point_a": [0, 1, 0],
                                 "body_b": "bob", "point_b": {"body": "bob", "offset": [0.1, "$bx / 10", 0]},
                                 "stiffness": 10}])");
  Model m = buildModel(d, "model.json");
  const ForceElement& e = m.forces[0];
  EXPECT_TRUE(e.parametric);
  EXPECT_DOUBLE_EQ(e.pb.x(), 1.1);
  EXPECT_DOUBLE_EQ(e.pb.y(), 0.1);
  EXPECT_NEAR(e.free_length.value, std::hypot(1.1, 0.9), 1e-15);  // no free length given: the reference length
  m.setParameter(m.findParameter("bx"), 2.0);
  EXPECT_DOUBLE_EQ(m.forces[0].pb.x(), 2.1);
  EXPECT_DOUBLE_EQ(m.forces[0].pb.y(), 0.2);
  EXPECT_NEAR(m.forces[0].free_length.value, std::hypot(2.1, 0.8), 1e-15);
  json bad = d;
  bad["forces"][0]["point_b"] = json::parse(R"({"body": "ground", "offset": [0, 0, 0]})");
  expectError(bad, {"/forces/0/point_b/body", "give [x, y, z]"});
  bad["forces"][0]["point_b"] = json::parse(R"({"body": "bob", "ofset": [0, 0, 0]})");
  expectError(bad, {"/forces/0/point_b", "ofset"});
}

TEST(ModelLoader, ValidModelLoads) {
  const Model m = buildModel(pendulum(), "model.json");
  EXPECT_EQ(m.nq(), 1);
  EXPECT_EQ(m.coordName(0), "pivot.angle");
  EXPECT_EQ(m.bodies[0].mass.param, 0);
}

// Measuring points: a pendulum's bob centre and a point 1 m further out; "cg" is the model's
// centre of mass; bad members name their JSON pointer.
TEST(ModelLoader, MeasuringPoints) {
  json d = pendulum();
  d["points"] = json::parse(R"([{"name": "tip", "body": "bob", "position": [2, 0, 0], "accelerometer": true},
                                {"name": "centre", "body": "bob", "position": "cg"}])");
  const Model m = buildModel(d, "model.json");
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.points[0].name, "tip");
  EXPECT_TRUE(m.points[0].accelerometer);
  EXPECT_FALSE(m.points[0].at_cg);
  EXPECT_TRUE(m.points[1].at_cg);
  EXPECT_DOUBLE_EQ(m.points[1].position.x(), 1.0);
  json bad = d;
  bad["points"][1]["position"] = "centre";
  expectError(bad, {"/points/1/position", "\"cg\""});
  bad = d;
  bad["points"][0]["body"] = "ground";
  expectError(bad, {"/points/0/body", "not with ground"});
  bad = d;
  bad["points"][1]["name"] = "tip";
  expectError(bad, {"/points/1/name", "duplicate point name"});
  bad = d;
  bad["points"][0]["position"] = json::array({1, 2});
  expectError(bad, {"/points/0/position"});
  bad = d;
  bad["points"][0]["mass"] = 1;
  expectError(bad, {"/points/0/mass", "unknown member"});
}

TEST(ModelLoader, UnknownKey) {
  json d = pendulum();
  d["bodies"][0]["colour"] = "red";
  expectError(d, {"/bodies/0/colour", "unknown member"});
}

TEST(ModelLoader, WrongType) {
  json d = pendulum();
  d["bodies"][0]["com"] = "here";
  expectError(d, {"/bodies/0/com", "expected an array"});
}

TEST(ModelLoader, UnknownBody) {
  json d = pendulum();
  d["joints"][0]["child"] = "bobby";
  expectError(d, {"/joints/0/child", "unknown body \"bobby\""});
}

TEST(ModelLoader, NonPositiveMass) {
  json d = pendulum();
  d["bodies"][0]["mass"] = 0.0;
  expectError(d, {"/bodies/0/mass", "positive"});
}

TEST(ModelLoader, NegativeInertia) {
  json d = pendulum();
  d["bodies"][0]["inertia"] = {-1, 1, 1, 0, 0, 0};
  expectError(d, {"/bodies/0/inertia", "positive semi-definite"});
}

TEST(ModelLoader, TriangleInequality) {
  json d = pendulum();
  d["bodies"][0]["inertia"] = {1, 1, 3, 0, 0, 0};
  expectError(d, {"/bodies/0/inertia", "triangle inequality"});
}

TEST(ModelLoader, ZeroAxis) {
  json d = pendulum();
  d["joints"][0]["axis"] = {0, 0, 0};
  expectError(d, {"/joints/0/axis", "non-zero"});
}

TEST(ModelLoader, DisconnectedBody) {
  json d = pendulum();
  d["bodies"].push_back({{"name", "lost"}, {"mass", 1.0}, {"com", {0, 0, 0}}, {"inertia", {1, 1, 1, 0, 0, 0}}});
  expectError(d, {"/bodies/1", "\"lost\" is not connected"});
}

TEST(ModelLoader, ParentCycleNotConnectedToGround) {
  json d = pendulum();
  d["bodies"].push_back({{"name", "a"}, {"mass", 1.0}, {"com", {0, 0, 0}}, {"inertia", {1, 1, 1, 0, 0, 0}}});
  d["bodies"].push_back({{"name", "b"}, {"mass", 1.0}, {"com", {0, 0, 0}}, {"inertia", {1, 1, 1, 0, 0, 0}}});
  d["joints"].push_back({{"name", "ab"}, {"type", "revolute"}, {"parent", "a"}, {"child", "b"}, {"point", {0, 0, 0}}, {"axis", {0, 0, 1}}});
  d["joints"].push_back({{"name", "ba"}, {"type", "revolute"}, {"parent", "b"}, {"child", "a"}, {"point", {0, 0, 0}}, {"axis", {0, 0, 1}}});
  expectError(d, {"/joints", "not connected to ground"});
}

TEST(ModelLoader, UnknownParameter) {
  json d = pendulum();
  d["bodies"][0]["mass"] = "$mass";
  expectError(d, {"/bodies/0/mass", "unknown parameter \"mass\""});
}

TEST(ModelLoader, SetOverridesParameterAndRejectsUnknown) {
  const Model m = buildModel(pendulum(), "model.json", {{"m", 3.0}});
  EXPECT_DOUBLE_EQ(m.bodies[0].mass.value, 3.0);
  EXPECT_THROW(buildModel(pendulum(), "model.json", {{"nope", 1.0}}), InputError);
}

TEST(ModelLoader, BadJointTypeAndCoordinateNames) {
  json d = pendulum();
  d["joints"][0]["type"] = "hinge";
  expectError(d, {"/joints/0/type", "unknown joint type"});
  json e = pendulum();
  e["joints"][0]["initial"] = {{"theta", 0.1}};
  expectError(e, {"/joints/0/initial/theta", "no coordinate \"theta\"", "angle"});
}

TEST(ModelLoader, NegativeSpringStiffnessAndBadDamperTable) {
  json d = pendulum();
  d["forces"] = json::array({{{"type", "spring_damper"}, {"body_a", "ground"}, {"point_a", {0, 1, 0}},
                              {"body_b", "bob"}, {"point_b", {1, 0, 0}}, {"stiffness", -5.0}}});
  expectError(d, {"/forces/0/stiffness", "negative"});
  d["forces"][0]["stiffness"] = 5.0;
  d["forces"][0]["damper_table"] = {{-1, 10}, {1, -10}};
  expectError(d, {"/forces/0/damper_table/1/1", "must not decrease"});
}

TEST(ModelLoader, KneeDamperChecksItsSmoothingBand) {
  json d = pendulum();
  d["forces"] = json::array({{{"type", "spring_damper"}, {"body_a", "ground"}, {"point_a", {0, 1, 0}},
                              {"body_b", "bob"}, {"point_b", {1, 0, 0}},
                              {"damper", {{"c1", 2.0}, {"c2", 1.0}, {"c3", 1.0}, {"c4", 0.5}, {"v11", 0.01},
                                          {"v22", -0.01}, {"smoothing", -0.002}}}}});
  expectError(d, {"/forces/0/damper/smoothing", "velocity >= 0 [m/s]"});
  d["forces"][0]["damper"]["smoothing"] = "$band";
  expectError(d, {"/forces/0/damper/smoothing", "band"});  // unknown parameter
  d["parameters"]["band"] = {{"value", 0.004}, {"unit", "m/s"}};
  const Model m = buildModel(d, "model.json");
  EXPECT_EQ(m.forces[0].knee_smoothing.param, m.findParameter("band"));
}

TEST(ModelLoader, LoopThatCannotBeClosed) {
  // A four-bar assembled at its reference configuration, but with an initial crank angle (90°)
// at which the coupler (1 m) and rocker (2.24 m) cannot reach: assembly must fail clearly.
  json d = json::parse(R"({
    "gravity": [0, -9.81, 0],
    "bodies": [
      {"name": "crank", "mass": 1, "com": [0, 0.5, 0], "inertia": [0.1, 0.001, 0.1, 0, 0, 0]},
      {"name": "coupler", "mass": 1, "com": [0.5, 1, 0], "inertia": [0.001, 0.1, 0.1, 0, 0, 0]},
      {"name": "rocker", "mass": 1, "com": [3, 0.5, 0], "inertia": [0.1, 0.001, 0.1, 0, 0, 0]}],
    "joints": [
      {"name": "a", "type": "revolute", "parent": "ground", "child": "crank", "point": [0, 0, 0], "axis": [0, 0, 1],
       "initial": 1.5708},
      {"name": "b", "type": "revolute", "parent": "crank", "child": "coupler", "point": [0, 1, 0], "axis": [0, 0, 1]},
      {"name": "c", "type": "revolute", "parent": "ground", "child": "rocker", "point": [3, 0, 0], "axis": [0, 0, 1]},
      {"name": "d", "type": "revolute", "parent": "coupler", "child": "rocker", "point": [1, 1, 0], "axis": [0, 0, 1]}]
  })");
  const Model m = buildModel(d, "model.json");
  Data<double> data(m);
  try {
    assemble(data);
    FAIL() << "assembly should fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be closed"), std::string::npos) << e.what();
  }
}

TEST(ModelLoader, CutJointDetectionAndEquationCount) {
  json d = json::parse(R"({
    "bodies": [{"name": "a", "mass": 1, "com": [0, 0, 0], "inertia": [1, 1, 1, 0, 0, 0]}],
    "joints": [
      {"name": "j1", "type": "revolute", "parent": "ground", "child": "a", "point": [0, 0, 0], "axis": [0, 0, 1]},
      {"name": "j2", "type": "spherical", "parent": "ground", "child": "a", "point": [0, 0, 0]}]
  })");
  const Model m = buildModel(d, "model.json");
  EXPECT_FALSE(m.joints[0].cut);
  EXPECT_TRUE(m.joints[1].cut);
  EXPECT_EQ(m.ncons(), 3);
}

TEST(ModelLoader, InvalidJsonNamesLine) {
  const std::string path = ::testing::TempDir() + "/bad_model.json";
  {
    std::ofstream f(path);
    f << "{\n  \"bodies\": [\n    {\"name\": \"x\",, }\n  ]\n}\n";
  }
  try {
    loadModel(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace camber
