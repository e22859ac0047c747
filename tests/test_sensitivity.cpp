// Direct differentiation with ADOL-C: state sensitivities against an analytic solution and
// against central finite differences of whole simulations.
#include <gtest/gtest.h>

#include "engine/sensitivity/direct_differentiation.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

SimulationOptions opts(double t_end, double dt, double rtol, double atol) {
  SimulationOptions o;
  o.t_end = t_end;
  o.dt_out = dt;
  o.integrator.rtol = rtol;
  o.integrator.atol = atol;
  return o;
}

// θ(t; L) = Θ(t sqrt(g/L)) for a point-mass pendulum released at rest, hence
// ∂θ/∂L = -θ̇ t / (2L) exactly.
TEST(Sensitivity, PendulumLengthMatchesAnalyticSolution) {
  const Model m = loadModel(test::benchmarkModel("a01-pendulum"));
  const SensitivityResult r = simulateWithSensitivities(m, opts(5.0, 0.01, 1e-10, 1e-12), selectParameters(m, {"L"}));
  const auto& t = test::channel(r.simulation, "t");
  const auto& w = test::channel(r.simulation, "qd.pivot.angle");
  const auto* s = r.find(0, "q.pivot.angle");
  ASSERT_NE(s, nullptr);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const double exact = -w[k] * t[k] / 2.0;
    worst = std::max(worst, std::abs((*s)[k] - exact));
    scale = std::max(scale, std::abs(exact));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(worst, 1e-6 * scale) << "max error " << worst << " of " << scale;
}

// AD sensitivities against central differences of two perturbed simulations.
void compareWithFiniteDifferences(const std::string& stem, const std::string& param, const std::string& channel,
                                  double t_end, double rel_step, double digits_tol) {
  const Model m = loadModel(test::benchmarkModel(stem));
  const SimulationOptions o = opts(t_end, 0.01, 1e-11, 1e-13);
  const SensitivityResult r = simulateWithSensitivities(m, o, selectParameters(m, {param}));
  const double b = m.parameters[static_cast<size_t>(m.findParameter(param))].value;
  const double h = rel_step * b;
  const SimulationResult rp = simulate(loadModel(test::benchmarkModel(stem), {{param, b + h}}), o);
  const SimulationResult rm = simulate(loadModel(test::benchmarkModel(stem), {{param, b - h}}), o);
  const auto& vp = test::channel(rp, channel);
  const auto& vm = test::channel(rm, channel);
  const auto* ad = r.find(0, channel);
  ASSERT_NE(ad, nullptr);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < vp.size(); ++k) {
    const double fd = (vp[k] - vm[k]) / (2 * h);
    worst = std::max(worst, std::abs((*ad)[k] - fd));
    scale = std::max(scale, std::abs(fd));
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, digits_tol * scale) << stem << " d" << channel << "/d" << param << ": max |AD - FD| " << worst
                                       << " of max |FD| " << scale;
}

TEST(Sensitivity, FlyballSpringStiffnessMatchesFiniteDifferences) {
  compareWithFiniteDifferences("a05-flyball-governor", "K", "q.hinge_left.angle", 2.0, 1e-4, 1e-5);
}
TEST(Sensitivity, FlyballDampingMatchesFiniteDifferences) {
  compareWithFiniteDifferences("a05-flyball-governor", "C", "q.slide.s", 2.0, 1e-4, 1e-5);
}
TEST(Sensitivity, SpringMassStiffnessMatchesFiniteDifferences) {
  compareWithFiniteDifferences("spring-mass", "k", "q.guide.s", 5.0, 1e-4, 1e-5);
}

}  // namespace
}  // namespace camber

namespace camber {
namespace {

// Closed loop: the dependent coordinates' sensitivities come from the AD position problem.
TEST(Sensitivity, SliderCrankClosedLoopMatchesFiniteDifferences) {
  compareWithFiniteDifferences("slider-crank", "m_slider", "q.crank.angle", 2.0, 1e-4, 1e-5);
  // Relative step 1e-5: with 1e-4 and 1e-3 the central difference itself is off by 1e-5 and
  // 2e-6 of its scale at t = 2 s (the perturbed runs take different step sequences), while 1e-5
  // agrees with AD to 1e-8; docs/sensitivity.md has the step study.
  compareWithFiniteDifferences("slider-crank", "I_fly", "q.crankpin.angle", 2.0, 1e-5, 1e-5);
}

// Sensitivities of the dependent coordinates are consistent with the constraints: the
// derivative of the closure equations along the sensitivity directions vanishes, which for the
// slider-crank means d(slider x)/db equals the derivative of the crank-rod geometry.
TEST(Sensitivity, DependentSensitivitiesSatisfyTheConstraints) {
  const Model m = loadModel(test::benchmarkModel("slider-crank"));
  SimulationOptions o = opts(1.0, 0.05, 1e-10, 1e-12);
  const SensitivityResult r = simulateWithSensitivities(m, o, selectParameters(m, {"I_fly"}));
  // Slider x = r cos θ + sqrt(l² - r² sin² θ): dx/db = (∂x/∂θ) dθ/db.
  const auto& th = test::channel(r.simulation, "q.crank.angle");
  const auto& dth = *r.find(0, "q.crank.angle");
  const auto& dx = *r.find(0, "q.guide.s");
  const double rc = 0.1, l = 0.3;
  for (size_t k = 0; k < th.size(); ++k) {
    const double s = std::sin(th[k]), c = std::cos(th[k]);
    const double dxdth = -rc * s - rc * rc * s * c / std::sqrt(l * l - rc * rc * s * s);
    EXPECT_NEAR(dx[k], dxdth * dth[k], 1e-9 * (1 + std::abs(dth[k])));
  }
}

}  // namespace
}  // namespace camber

#include "engine/maneuvers/maneuver.hpp"

namespace camber {
namespace {

std::string coachFile() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }
Maneuver coachManeuver(const std::string& stem, double t_end, double rtol) {
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/" + stem + ".json");
  man.t_end = t_end;
  man.dt_out = 0.01;
  man.integrator.rtol = rtol;
  man.integrator.atol = 1e-2 * rtol;
  return man;
}

// AD on the coach against central differences of whole runs (equilibrium included).
void coachAgainstFiniteDifferences(const std::string& stem, double t_end, const std::string& param,
                                   const std::vector<std::string>& channels, double rel_step, double tol) {
  const Maneuver man = coachManeuver(stem, t_end, 1e-9);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const SensitivityResult r = simulateWithSensitivities(m, maneuverOptions(man), selectParameters(m, {param}));
  const double b = m.parameters[static_cast<size_t>(m.findParameter(param))].value, h = rel_step * std::abs(b);
  const SimulationResult rp = simulate(applyManeuver(loadModel(coachFile(), {{param, b + h}}), man), maneuverOptions(man));
  const SimulationResult rm = simulate(applyManeuver(loadModel(coachFile(), {{param, b - h}}), man), maneuverOptions(man));
  for (const std::string& ch : channels) {
    const auto& vp = test::channel(rp, ch);
    const auto& vm = test::channel(rm, ch);
    const auto* ad = r.find(0, ch);
    ASSERT_NE(ad, nullptr) << ch;
    double worst = 0, scale = 0;
    for (size_t k = 0; k < vp.size(); ++k) {
      const double fd = (vp[k] - vm[k]) / (2 * h);
      worst = std::max(worst, std::abs((*ad)[k] - fd));
      scale = std::max(scale, std::abs(fd));
    }
    EXPECT_GT(scale, 0.0) << ch;
    EXPECT_LT(worst, tol * scale) << "coach " << stem << " d" << ch << "/d" << param << ": max |AD - FD| " << worst
                                  << " of max |FD| " << scale;
  }
}

// The initial sensitivities of a run that starts in equilibrium (implicit function theorem on
// the equilibrium equations, exact Jacobians from ADOL-C) against differences of equilibria.
TEST(Sensitivity, CoachEquilibriumStateMatchesFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer", 0.05, "l0_f", {"q.chassis.z", "q.chassis.pitch", "q.upper_arm_fl.angle"},
                                1e-4, 1e-5);
  coachAgainstFiniteDifferences("step-steer", 0.05, "k_r", {"q.chassis.z", "q.chassis.pitch", "q.stab_rl.angle"}, 1e-4,
                                1e-5);
}

// Through the step steer's transient: roll against the front stabilizer bar stiffness.
TEST(Sensitivity, CoachStepSteerRollMatchesFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer", 1.6, "k_stab_f", {"q.chassis.roll", "vehicle.roll"}, 1e-3, 1e-5);
}

// Accelerations: the central difference of d(a_y)/dk_stab_f is limited by truncation at large
// steps and by integrator noise at small ones (relative error 1.7e-3, 2.0e-4, 1.9e-5, 1.8e-5 at
// relative steps 3e-2, 1e-2, 3e-3, 1e-3 with rtol 1e-9: `camber fd-study ... --params k_stab_f
// --channel vehicle.ay --t-end 1.6 --rtol 1e-9 --atol 1e-11`), so the comparison takes 3e-3 and
// 4 digits; ImplicitDynamicsEqualsFullAD checks the AD accelerations to rounding.
TEST(Sensitivity, CoachStepSteerLateralAccelerationMatchesFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer", 1.6, "k_stab_f", {"vehicle.ay"}, 3e-3, 1e-4);
}

}  // namespace
}  // namespace camber

namespace camber {
namespace {

// Every channel's derivatives of two runs agree to `tol` of their scale.
void expectSameSensitivities(const Model& m, const std::vector<int>& sel, const SensitivityResult& a,
                             const SensitivityResult& b, double tol) {
  ASSERT_EQ(a.names, b.names);
  for (size_t j = 0; j < sel.size(); ++j)
    for (const char* ch : {"q.chassis.z", "qd.chassis.pitch", "qdd.chassis.z", "vehicle.az", "tire.fl.fz"}) {
      const auto& x = *a.find(j, ch);
      const auto& y = *b.find(j, ch);
      double worst = 0, scale = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        worst = std::max(worst, std::abs(x[k] - y[k]));
        scale = std::max(scale, std::abs(y[k]));
      }
      EXPECT_GT(scale, 0.0) << ch;
      EXPECT_LT(worst, tol * scale) << ch << " d/d" << m.parameters[static_cast<size_t>(sel[j])].name;
    }
}

// Two ways of differentiating the dynamics stage must agree to rounding: ADOL-C through the
// whole evaluation (mass matrix and Cholesky in AD scalars) and the implicit function theorem on
// Maggi's equations with double solves (the default).
TEST(Sensitivity, ImplicitDynamicsEqualsFullAD) {
  const Maneuver man = coachManeuver("speed-bumps", 0.7, 1e-8);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const auto sel = selectParameters(m, {"l0_f", "c1_r", "k_f"});
  const SensitivityResult a = simulateWithSensitivities(m, maneuverOptions(man), sel, SensitivityMethod::ImplicitDynamics);
  const SensitivityResult b = simulateWithSensitivities(m, maneuverOptions(man), sel, SensitivityMethod::FullAD);
  expectSameSensitivities(m, sel, a, b, 1e-6);
}

// ADOL-C's tape (recorded, replayed by fov_forward, recorded again when a replay no longer
// reproduces the double evaluation) against the traceless default, through the front wheels'
// first bump (contact on the bump, damper breakpoints): the same sensitivities, tapes reused
// between branch changes and recorded again at them.
TEST(Sensitivity, TapeEqualsTraceless) {
  Maneuver man = coachManeuver("speed-bumps", 0.8, 1e-8);
  man.road.bumps.resize(1);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const auto sel = selectParameters(m, {"l0_f", "c1_f"});
  const SensitivityResult a = simulateWithSensitivities(m, maneuverOptions(man), sel, SensitivityMethod::ImplicitDynamics);
  const SensitivityResult b = simulateWithSensitivities(m, maneuverOptions(man), sel, SensitivityMethod::Tape);
  // A replay is accepted within 1e-6 of ẏ (taped_rhs.cpp), so the two runs' step sequences part
  // slightly: worst measured difference 1.2e-6 of the scale (qd.chassis.pitch, tire.fl.fz / l0_f).
  expectSameSensitivities(m, sel, a, b, 5e-6);
  EXPECT_GT(b.tapes, 1);                // branch changes were detected and retaped
  EXPECT_GT(b.tape_replays, b.tapes);   // and tapes were reused in between
  EXPECT_GT(b.tape_rejections, 0);
  EXPECT_EQ(a.tapes, 0);
}

}  // namespace
}  // namespace camber
