// Geometry as design parameters: parameter expressions in the model file (engine/model/expression)
// and hardpoints (joint, constraint and spring points that depend on parameters), differentiated
// exactly through the position problem, the equilibrium and the dynamics, against central
// differences of whole runs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "engine/core/errors.hpp"
#include "engine/core/forward_ad.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/kinematics/suspension.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/model/expression.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

// ---------------------------------------------------------------------------------------------
// Expressions
// ---------------------------------------------------------------------------------------------
int lookupAB(const std::string& n) { return n == "a" ? 0 : n == "b" ? 1 : n == "track" ? 2 : -1; }
double eval(const std::string& text, std::vector<double> p = {0.3, -1.7, 2.05}) {
  return evaluate(*parseExpression(text, lookupAB), p);
}

TEST(Expression, PrecedenceAssociativityAndFunctions) {
  EXPECT_DOUBLE_EQ(eval("1 + 2 * 3 ^ 2"), 19.0);
  EXPECT_DOUBLE_EQ(eval("(1 + 2) * 3"), 9.0);
  EXPECT_DOUBLE_EQ(eval("-2 ^ 2"), -4.0);       // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(eval("2 ^ -1"), 0.5);
  EXPECT_DOUBLE_EQ(eval("2 ^ 3 ^ 2"), 512.0);   // right-associative
  EXPECT_DOUBLE_EQ(eval("8 / 4 / 2"), 1.0);     // left-associative
  EXPECT_DOUBLE_EQ(eval("10 - 4 - 3"), 3.0);
  EXPECT_DOUBLE_EQ(eval("1.5e-3 * 2"), 3e-3);
  EXPECT_DOUBLE_EQ(eval("hypot(3, 4)"), 5.0);
  EXPECT_DOUBLE_EQ(eval("atan2(1, 1)"), std::atan(1.0));
  EXPECT_DOUBLE_EQ(eval("2 * pi"), 2 * M_PI);
  EXPECT_DOUBLE_EQ(eval("$track / 2 + $a"), 2.05 / 2 + 0.3);
  EXPECT_DOUBLE_EQ(eval("-$b"), 1.7);
  EXPECT_DOUBLE_EQ(eval("abs($b) * sqrt(4)"), 3.4);
  EXPECT_DOUBLE_EQ(eval("sin($a)^2 + cos($a)^2"), std::pow(std::sin(0.3), 2) + std::pow(std::cos(0.3), 2));
  EXPECT_DOUBLE_EQ(eval("asin(0.5) + acos(0.5) + atan(1) + tan(0.2)"), std::asin(0.5) + std::acos(0.5) + std::atan(1.0) + std::tan(0.2));
  // Constants fold; a lone reference is a reference.
  EXPECT_EQ(parseExpression("0.5 * 0.84 + 1", lookupAB)->op, Expr::Op::Const);
  EXPECT_EQ(parseExpression(" ( $a ) ", lookupAB)->op, Expr::Op::Param);
  EXPECT_EQ(expressionParameters(*parseExpression("$a * $track - $a", lookupAB)), (std::vector<int>{0, 2}));
}

void expectParseError(const std::string& text, size_t position, const std::string& fragment) {
  try {
    parseExpression(text, lookupAB);
    ADD_FAILURE() << "no error for \"" << text << "\"";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.position(), position) << text << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << text << ": " << e.what();
  }
}

TEST(Expression, ErrorsNameThePositionAndWhatWasExpected) {
  expectParseError("$a + $nope", 6, "unknown parameter \"nope\"");
  expectParseError("1 +", 4, "found the end of the expression");
  expectParseError("(1 + 2", 7, "expected \")\"");
  expectParseError("1 2", 3, "expected an operator");
  expectParseError("track / 2", 1, "parameters are written \"$track\"");
  expectParseError("sqrt 2", 6, "expected \"(\" after the function sqrt");
  expectParseError("atan2(1)", 8, "takes two arguments");
  expectParseError("2 ^ $a", 5, "the exponent of ^ must be a constant");
  expectParseError("", 1, "an empty expression");
  expectParseError("$", 2, "expected a parameter name");
  expectParseError("1 + * 2", 5, "expected a number");
  expectParseError(std::string(300, '(') + "1" + std::string(300, ')'), 101, "nested too deeply");
  std::string chain = "$a";
  for (int i = 0; i < 1200; ++i) chain += " + $a";  // 1200 additions: a tree 1200 deep
  expectParseError(chain, 5 * 1001, "too long (more than 1000 operations)");  // just after the 1001st "+"
  chain = "$a";
  for (int i = 0; i < 999; ++i) chain += " + $a";
  EXPECT_NEAR(eval(chain), 1000 * 0.3, 1e-10);
}

TEST(Expression, PrintsTextThatParsesBackToTheSameValue) {
  const auto name = [](int i) { return std::string(i == 0 ? "a" : i == 1 ? "b" : "track"); };
  for (const char* text : {"1 + 2 * 3 ^ 2", "-$a ^ 2", "($a - $b) - ($track - 1)", "$a / ($b * 2) / 3",
                           "atan2($a, -$b) + hypot($a, 2)", "-(-$b)", "2 ^ -1.5 * $a", "($a + 1) ^ 3",
                           "sqrt(abs($b)) - cos($a) * -0.25"}) {
    const ExprPtr e = parseExpression(text, lookupAB);
    const std::string printed = toString(*e, name);
    EXPECT_DOUBLE_EQ(eval(printed), eval(text)) << text << " printed as " << printed;
  }
}

// Forward AD of an expression (the path every hardpoint takes) against the analytic derivative.
TEST(Expression, ForwardDerivativesAreExact) {
  const ExprPtr e = parseExpression("sin($a) * $b ^ 3 / hypot($a, $b) + atan2($b, $a)", lookupAB);
  const double a = 0.3, b = -1.7;
  std::vector<Fwd> p(3);
  for (int i = 0; i < 3; ++i) {
    p[static_cast<size_t>(i)].value() = i == 0 ? a : i == 1 ? b : 2.05;
    p[static_cast<size_t>(i)].derivatives().setZero();
    p[static_cast<size_t>(i)].derivatives()(i) = 1.0;
  }
  const Fwd v = evaluate(*e, p);
  const double h = std::hypot(a, b);
  const double da = std::cos(a) * b * b * b / h - std::sin(a) * b * b * b * a / (h * h * h) - b / (a * a + b * b);
  const double db = 3 * std::sin(a) * b * b / h - std::sin(a) * b * b * b * b / (h * h * h) + a / (a * a + b * b);
  EXPECT_NEAR(v.derivatives()(0), da, 1e-14 * std::abs(da));
  EXPECT_NEAR(v.derivatives()(1), db, 1e-14 * std::abs(db));
  EXPECT_EQ(v.derivatives()(2), 0.0);
}

// ---------------------------------------------------------------------------------------------
// The model file
// ---------------------------------------------------------------------------------------------
// A pendulum whose pivot is a hardpoint (tests/data/models/hardpoint-pendulum.json): the bob's
// centre of mass stays at x = 1 (reference), the pivot at x = $px, so its length is 1 - px.
// (Its bad variants are in test_model_loader.cpp.)
std::string pendulumFile() { return std::string(CAMBER_SOURCE_DIR) + "/tests/data/models/hardpoint-pendulum.json"; }

TEST(Hardpoints, ExpressionsAndHardpointsLoad) {
  Model m = loadModel(pendulumFile());
  ASSERT_TRUE(m.hasParametricGeometry());
  EXPECT_TRUE(m.joints[0].parametric);
  EXPECT_TRUE(m.nodes[0].parametric);
  EXPECT_EQ(m.nodes[0].point_r[0].param, m.findParameter("px"));
  EXPECT_TRUE(m.bodies[0].inertia[2].expr != nullptr);
  EXPECT_DOUBLE_EQ(m.bodies[0].inertia[2].value, 0.005);
  // Model::setParameter moves the hardpoint's double geometry too.
  m.setParameter(m.findParameter("px"), 0.1);
  EXPECT_DOUBLE_EQ(m.nodes[0].point.x(), 0.1);
  EXPECT_DOUBLE_EQ(m.joints[0].point.x(), 0.1);
}

// DDM against central differences of whole runs (setParameter ± h) on a pendulum model, at two
// tolerances, for the given channels.
void pendulumAgainstFiniteDifferences(const std::string& file, const std::string& param,
                                      const std::vector<std::string>& channels, double h) {
  for (double rtol : {1e-8, 1e-10}) {
    Model m = loadModel(file);
    SimulationOptions o;
    o.t_end = 1.0;
    o.dt_out = 0.01;
    o.integrator.rtol = rtol;
    o.integrator.atol = 1e-2 * rtol;
    const int k = m.findParameter(param);
    const double b = m.parameters[static_cast<size_t>(k)].value;
    const SensitivityResult r = simulateWithSensitivities(m, o, selectParameters(m, {param}));
    SimulationOptions fo = o;
    fo.integrator.rtol = 1e-12;
    fo.integrator.atol = 1e-14;
    Model mp = m, mm = m;
    mp.setParameter(k, b + h);
    mm.setParameter(k, b - h);
    const SimulationResult rp = simulate(mp, fo), rm = simulate(mm, fo);
    for (const std::string& ch : channels) {
      const auto& ad = *r.find(0, ch);
      const auto& vp = test::channel(rp, ch);
      const auto& vm = test::channel(rm, ch);
      double worst = 0, scale = 0;
      for (size_t i = 0; i < vp.size(); ++i) {
        const double fd = (vp[i] - vm[i]) / (2 * h);
        worst = std::max(worst, std::abs(ad[i] - fd));
        scale = std::max(scale, std::abs(fd));
      }
      EXPECT_GT(scale, 0.1) << ch;  // the parameter moves the swing: the phase moves
      EXPECT_LT(worst, 3e-5 * scale) << param << " " << ch << " rtol " << rtol << ": max |AD - FD| " << worst << " of "
                                     << scale;
    }
  }
}

// The pendulum's period follows its length 1 - px, and the angle's sensitivity to the pivot
// position is that of the parameter it names.
TEST(Hardpoints, PendulumPivotSensitivityMatchesFiniteDifferences) {
  pendulumAgainstFiniteDifferences(pendulumFile(), "px", {"q.pivot.angle", "qd.pivot.angle"}, 1e-5);
}

// A joint axis that depends on a parameter: gravity drives the swing with g cos(tilt), and the
// bob leaves the x-y plane; the sensitivities of the swing and of the bob's height out of the
// plane (pos.bob.z) against central differences.
TEST(Hardpoints, TiltedAxisSensitivityMatchesFiniteDifferences) {
  const std::string file = std::string(CAMBER_SOURCE_DIR) + "/tests/data/models/tilted-axis-pendulum.json";
  Model m = loadModel(file);
  ASSERT_TRUE(m.joints[0].axis_parametric && m.nodes[0].axis_parametric);
  EXPECT_NEAR(m.nodes[0].axis.y(), std::sin(0.3), 1e-15);
  m.setParameter(m.findParameter("tilt"), 0.5);  // the double geometry follows
  EXPECT_NEAR(m.nodes[0].axis.z(), std::cos(0.5), 1e-15);
  EXPECT_NEAR(m.joints[0].frame.col(2).y(), std::sin(0.5), 1e-15);
  EXPECT_NEAR(m.joints[0].frame.col(0).dot(m.joints[0].frame.col(2)), 0.0, 1e-15);
  pendulumAgainstFiniteDifferences(file, "tilt", {"q.pivot.angle", "qd.pivot.angle", "pos.bob.z"}, 1e-5);
}

// A parametric axis that a parameter value makes the zero vector is refused with the joint's path,
// at load (--set) and when an optimizer or a sweep sets the value.
TEST(Hardpoints, ZeroParametricAxisIsRefused) {
  const std::string file = testing::TempDir() + "zero-axis-pendulum.json";
  std::ofstream(file) << R"({"name": "p", "gravity": [0, -9.81, 0],
    "parameters": {"a": {"value": 1.0, "unit": "-", "description": "axis scale"}},
    "bodies": [{"name": "bob", "mass": 1, "com": [1, 0, 0], "inertia": [0.01, 0.01, 0.01, 0, 0, 0]}],
    "joints": [{"name": "pivot", "type": "revolute", "parent": "ground", "child": "bob", "point": [0, 0, 0],
                "axis": [0, 0, "$a"]}]})";
  Model m = loadModel(file);
  m.setParameter(m.findParameter("a"), 2.0);  // any non-zero length: the axis is normalised
  EXPECT_NEAR(m.nodes[0].axis.z(), 1.0, 1e-15);
  try {
    m.setParameter(m.findParameter("a"), 0.0);
    ADD_FAILURE() << "a zero axis was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/joints/0/axis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadModel(file, {{"a", 0.0}}), InputError);
  std::remove(file.c_str());
}

// ---------------------------------------------------------------------------------------------
// The coach's front hardpoints
// ---------------------------------------------------------------------------------------------
using test::coachFile;
using test::coachManeuver;

TEST(Hardpoints, CoachFrontHardpointsAreMirroredParameters) {
  const Model m = loadModel(coachFile());
  ASSERT_TRUE(m.hasParametricGeometry());
  int hardpoints = 0, inclinations = 0;
  for (const Parameter& p : m.parameters)
    if (p.name.rfind("hp_", 0) == 0) {
      EXPECT_FALSE(p.design) << p.name;  // the paper's 19 stay the default set
      if (p.unit == "rad") {
        ++inclinations;  // the wishbones' inner axes, +-0.05 rad
        EXPECT_NEAR(p.upper - p.lower, 0.1, 1e-12) << p.name;
        continue;
      }
      ++hardpoints;
      EXPECT_EQ(p.unit, "m");
      EXPECT_NEAR(p.upper - p.lower, 0.04, 1e-12) << p.name;
    }
  EXPECT_EQ(hardpoints, 15);
  EXPECT_EQ(inclinations, 2);
  auto joint = [&m](const std::string& n) -> const Joint& {
    for (const Joint& j : m.joints)
      if (j.name == n) return j;
    throw std::runtime_error(n);
  };
  const Joint& l = joint("upper_ball_fl");
  const Joint& r = joint("upper_ball_fr");
  EXPECT_TRUE(l.parametric && r.parametric && l.cut);
  EXPECT_EQ(l.point_r[1].param, m.findParameter("hp_ubj_y"));
  ASSERT_TRUE(r.point_r[1].expr != nullptr);
  EXPECT_EQ(expressionParameters(*r.point_r[1].expr), std::vector<int>{m.findParameter("hp_ubj_y")});
  EXPECT_DOUBLE_EQ(r.point.y(), -l.point.y());
}

// Moving a hardpoint with Model::setParameter (what studies and the optimizer do) gives the run
// of the model loaded with that value.
TEST(Hardpoints, SetParameterMovesTheCoachAsLoadingWithTheValue) {
  const Maneuver man = coachManeuver("step-steer", 1.3, 1e-8);
  Model a = applyManeuver(loadModel(coachFile()), man);
  const double z = a.parameters[static_cast<size_t>(a.findParameter("hp_tro_z"))].value;
  a.setParameter(a.findParameter("hp_tro_z"), z + 0.015);
  a.setParameter(a.findParameter("hp_ubj_x"), -0.035);
  const Model b = applyManeuver(loadModel(coachFile(), {{"hp_tro_z", z + 0.015}, {"hp_ubj_x", -0.035}}), man);
  const SimulationResult ra = simulate(a, maneuverOptions(man)), rb = simulate(b, maneuverOptions(man));
  for (const char* ch : {"vehicle.cg.ay", "q.chassis.roll", "tire.fl.alpha", "q.lower_arm_fl.angle"}) {
    const auto& x = test::channel(ra, ch);
    const auto& y = test::channel(rb, ch);
    ASSERT_EQ(x.size(), y.size());
    for (size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], y[k], 1e-12 + 1e-9 * std::abs(y[k])) << ch << " sample " << k;
  }
}

// Hardpoint sensitivities on the coach (AD, rtol 1e-9) against central differences of whole runs
// (rtol 1e-11 unless given, equilibrium included) with an absolute step h [m].
void hardpointAgainstFiniteDifferences(const std::string& stem, double t_end, const std::string& param,
                                       const std::vector<std::string>& channels, double h, double tol,
                                       double fd_rtol = 1e-11) {
  test::coachSensitivityAgainstFiniteDifferences(stem, t_end, param, channels, h, tol, fd_rtol);
}

// Static ride height and attitude against the wishbone pivots and the lower ball joint (the
// equilibrium's implicit function theorem with hardpoints in the closure equations).
TEST(Hardpoints, CoachEquilibriumMatchesFiniteDifferences) {
  hardpointAgainstFiniteDifferences("step-steer", 0.05, "hp_ua_z", {"q.chassis.z", "q.chassis.pitch", "q.upper_arm_fl.angle"},
                                    1e-4, 1e-5, 1e-9);
  hardpointAgainstFiniteDifferences("step-steer", 0.05, "hp_lbj_y", {"q.chassis.z", "q.lower_arm_fl.angle", "tire.fl.camber"},
                                    1e-4, 1e-5, 1e-9);
}

// Through the step steer's transient: the track rod's outer ball height (roll steer) and the
// upper ball joint's fore-aft position (caster) against a_y, roll and the front slip angle.
TEST(Hardpoints, CoachStepSteerMatchesFiniteDifferences) {
  hardpointAgainstFiniteDifferences("step-steer", 1.6, "hp_tro_z", {"vehicle.cg.ay", "q.chassis.roll", "tire.fl.alpha"},
                                    1e-4, 2e-4);
  hardpointAgainstFiniteDifferences("step-steer", 1.6, "hp_ubj_x", {"vehicle.cg.ay", "tire.fl.mz"}, 1e-4, 2e-4);
}

// Over a speed bump: the lower wishbone pivot height against the front vertical motion; the
// lower wishbones' axis inclination (anti-dive geometry: the wheel's path tilts in the side view)
// against pitch, the front vertical acceleration and the tire's longitudinal force.
TEST(Hardpoints, CoachBumpMatchesFiniteDifferences) {
  hardpointAgainstFiniteDifferences("speed-bumps", 1.2, "hp_la_z", {"q.chassis.z", "vehicle.cg.az", "tire.fl.fy"}, 1e-4, 2e-4);
  hardpointAgainstFiniteDifferences("speed-bumps", 1.2, "hp_la_incl", {"q.chassis.pitch", "vehicle.cg.az", "tire.fl.fx"},
                                    1e-4, 2e-4);
}

// The handling objective's exact gradient with respect to hardpoints (evaluate, projects and the
// optimizer take this path), against central differences of the whole evaluation.
TEST(Hardpoints, HandlingObjectiveGradientMatchesFiniteDifferences) {
  const Maneuver man = coachManeuver("step-steer", 2.6, 1e-9);
  const Maneuver fd_man = coachManeuver("step-steer", 2.6, 1e-11);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const std::vector<std::string> names = {"hp_tro_z", "hp_ubj_y"};
  const std::vector<int> sel = selectParameters(m, names);
  const Evaluation ad = evaluateManeuver(m, man, sel);
  for (size_t j = 0; j < sel.size(); ++j) {
    const double b = m.parameters[static_cast<size_t>(sel[j])].value, h = 1e-4;
    const double vp = evaluateManeuver(applyManeuver(loadModel(coachFile(), {{names[j], b + h}}), fd_man), fd_man, {}).objective.value;
    const double vm = evaluateManeuver(applyManeuver(loadModel(coachFile(), {{names[j], b - h}}), fd_man), fd_man, {}).objective.value;
    const double fd = (vp - vm) / (2 * h);
    EXPECT_NE(fd, 0.0);
    EXPECT_NEAR(ad.objective.gradient[j], fd, 2e-4 * std::abs(fd)) << names[j];
    const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
    EXPECT_DOUBLE_EQ(ad.objective.gradient_normalised[j], (p.upper - p.lower) * ad.objective.gradient[j]);
  }
}

// Kinematics: the design-position characteristics' exact derivatives with respect to
// hardpoints (camber kinematics --params) against central differences of sweeps of models
// loaded with the hardpoint moved, and the kingpin inclination's against its closed form.
KinematicsResult designKinematics(const std::map<std::string, double>& set, const std::vector<std::string>& params) {
  const Model m = loadModel(coachFile(), set);
  KinematicsOptions o;
  o.coordinate = "lower_arm_fl.angle";
  o.tire = "fl";
  o.from = -0.05;
  o.to = 0.05;
  o.points = 3;  // q = 0 is the middle point: the design position
  if (!params.empty()) o.params = selectParameters(m, params);
  return suspensionKinematics(m, o);
}

TEST(Hardpoints, KinematicsDerivativesMatchFiniteDifferences) {
  const std::vector<std::string> names = {"hp_tro_z", "hp_tri_z", "hp_la_z", "hp_ua_y", "hp_ubj_y", "hp_lbj_x", "hp_la_incl"};
  const KinematicsResult ad = designKinematics({}, names);
  ASSERT_EQ(ad.derivatives.size(), names.size());
  const Model m = loadModel(coachFile());
  const double h = 1e-5;  // [m]
  for (size_t j = 0; j < names.size(); ++j) {
    const double b = m.parameters[static_cast<size_t>(m.findParameter(names[j]))].value;
    const KinematicsPoint p = designKinematics({{names[j], b + h}}, {}).points[1];
    const KinematicsPoint q = designKinematics({{names[j], b - h}}, {}).points[1];
    const KinematicsPoint& d = ad.derivatives[j];
    const std::pair<const char*, std::array<double, 3>> fields[] = {
        {"bump steer", {d.dsteer_dtravel, p.dsteer_dtravel, q.dsteer_dtravel}},
        {"camber gain", {d.dcamber_dtravel, p.dcamber_dtravel, q.dcamber_dtravel}},
        {"wheel path", {d.dx_dtravel, p.dx_dtravel, q.dx_dtravel}},
        {"roll centre", {d.roll_centre, p.roll_centre, q.roll_centre}},
        {"kingpin", {d.kingpin, p.kingpin, q.kingpin}},
        {"caster", {d.caster, p.caster, q.caster}},
        {"kingpin offset", {d.kingpin_offset, p.kingpin_offset, q.kingpin_offset}},
        {"half track", {d.half_track, p.half_track, q.half_track}}};
    for (const auto& [what, v] : fields) {
      const double fd = (v[1] - v[2]) / (2 * h);
      EXPECT_NEAR(v[0], fd, 1e-6 * std::abs(fd) + 1e-7) << what << " d/d" << names[j];
    }
  }
  // Bump steer moves with the track rod's ends (the toe curve's slope), the roll centre with the
  // wishbone pivots; both at rates a suspension engineer would recognise.
  EXPECT_GT(std::abs(ad.derivatives[0].dsteer_dtravel), 1.0);  // [rad/m per m]: 0.16 deg/m per mm
  EXPECT_GT(std::abs(ad.derivatives[2].roll_centre), 1.0);     // [m/m]: 3.9 mm per mm
  // The kingpin inclination against the lower ball joint's lateral position in closed form:
  // KPI = atan(-u_y / u_z), u = upper - lower ball joint, so dKPI/dy_lbj = u_z / (u_y² + u_z²).
  const KinematicsResult kp = designKinematics({}, {"hp_lbj_y"});
  const auto val = [&m](const char* n) { return m.parameters[static_cast<size_t>(m.findParameter(n))].value; };
  const double uy = val("hp_ubj_y") - val("hp_lbj_y"), uz = val("hp_ubj_z") - val("hp_lbj_z");
  EXPECT_NEAR(kp.derivatives[0].kingpin, uz / (uy * uy + uz * uz), 1e-12);
}

// Along the curve, at fixed travel: the exact derivatives against central differences of models
// loaded with the hardpoint moved, each perturbed curve interpolated (quadratic in travel,
// through three points 2 mrad apart) at the unperturbed point's travel; and at the design
// position they are the design-position derivatives.
TEST(Hardpoints, KinematicsCurveDerivativesAtFixedTravelMatchFiniteDifferences) {
  const std::vector<std::string> names = {"hp_tro_z", "hp_la_z", "hp_lbj_y", "hp_ua_incl"};
  auto sweep = [](const std::map<std::string, double>& set, const std::vector<std::string>& params, double from,
                  double to, int points) {
    const Model m = loadModel(coachFile(), set);
    KinematicsOptions o;
    o.coordinate = "lower_arm_fl.angle";
    o.tire = "fl";
    o.from = from;
    o.to = to;
    o.points = points;
    if (!params.empty()) o.params = selectParameters(m, params);
    return suspensionKinematics(m, o);
  };
  const KinematicsResult ad = sweep({}, names, -0.1, 0.1, 5);  // q = -0.1, -0.05, 0, 0.05, 0.1 rad
  ASSERT_EQ(ad.curve_derivatives.size(), names.size());
  const Model m = loadModel(coachFile());
  const double h = 1e-5, delta = 2e-3;  // [m], [rad]
  // The characteristics of a sweep point as an array, and their quadratic interpolation in travel.
  auto fields = [](const KinematicsPoint& p) {
    return std::array<double, 9>{p.q, p.steer, p.camber, p.half_track, p.roll_centre, p.dsteer_dtravel, p.dcamber_dtravel,
                                 p.kingpin_offset, p.dx_dtravel};
  };
  const char* what[] = {"q", "toe", "camber", "half track", "roll centre", "bump steer", "camber gain", "kingpin offset",
                        "wheel path"};
  auto atTravel = [&](const KinematicsResult& r, double t) {
    std::array<double, 9> out{};
    const double t0 = r.points[0].travel, t1 = r.points[1].travel, t2 = r.points[2].travel;
    const double l0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2)), l1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2)),
                 l2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
    for (size_t f = 0; f < out.size(); ++f)
      out[f] = l0 * fields(r.points[0])[f] + l1 * fields(r.points[1])[f] + l2 * fields(r.points[2])[f];
    return out;
  };
  for (size_t j = 0; j < names.size(); ++j) {
    const double b = m.parameters[static_cast<size_t>(m.findParameter(names[j]))].value;
    ASSERT_EQ(ad.curve_derivatives[j].size(), ad.points.size());
    for (size_t i = 0; i < ad.points.size(); ++i) {
      const KinematicsPoint& d = ad.curve_derivatives[j][i];
      EXPECT_NEAR(d.travel, 0.0, 1e-12) << "the travel is held";
      const double q = ad.points[i].q, t = ad.points[i].travel;
      if (q == 0.0) {
        // The design position: the same derivatives as at the design position, and no shift.
        EXPECT_NEAR(d.q, 0.0, 1e-12);
        EXPECT_NEAR(d.dsteer_dtravel, ad.derivatives[j].dsteer_dtravel, 1e-12 * (1 + std::abs(d.dsteer_dtravel)));
        EXPECT_NEAR(d.roll_centre, ad.derivatives[j].roll_centre, 1e-12 * (1 + std::abs(d.roll_centre)));
        continue;
      }
      const auto plus = atTravel(sweep({{names[j], b + h}}, {}, q - delta, q + delta, 3), t);
      const auto minus = atTravel(sweep({{names[j], b - h}}, {}, q - delta, q + delta, 3), t);
      const auto a = fields(d);
      for (size_t f = 0; f < a.size(); ++f) {
        const double fd = (plus[f] - minus[f]) / (2 * h);
        EXPECT_NEAR(a[f], fd, 2e-5 * std::abs(fd) + 2e-6) << what[f] << " d/d" << names[j] << " at q = " << q;
      }
    }
  }
  // Lowering the lower arm's inner pivot (hp_la_z) moves the roll centre at every travel, and the
  // outer track-rod ball's height (hp_tro_z) moves the toe curve more the further from design.
  for (const KinematicsPoint& d : ad.curve_derivatives[1]) EXPECT_GT(std::abs(d.roll_centre), 1.0);
  EXPECT_GT(std::abs(ad.curve_derivatives[0].front().steer), std::abs(ad.curve_derivatives[0][1].steer));
}

}  // namespace
}  // namespace camber
