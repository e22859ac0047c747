// Direct differentiation with ADOL-C: state sensitivities against an analytic solution and
// against central finite differences of whole simulations.
#include <stdexcept>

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

// AD sensitivities against central differences of two perturbed simulations: max |AD - FD| over
// the run, relative to max |FD|.
double finiteDifferenceError(const std::string& stem, const std::string& param, const std::string& channel,
                             double t_end, double rel_step) {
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
  if (ad == nullptr) throw std::runtime_error("no sensitivity channel " + channel);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < vp.size(); ++k) {
    const double fd = (vp[k] - vm[k]) / (2 * h);
    worst = std::max(worst, std::abs((*ad)[k] - fd));
    scale = std::max(scale, std::abs(fd));
  }
  if (!(scale > 0)) throw std::runtime_error("central differences of " + channel + " are zero");
  return worst / scale;
}

void compareWithFiniteDifferences(const std::string& stem, const std::string& param, const std::string& channel,
                                  double t_end, double rel_step, double digits_tol) {
  EXPECT_LT(finiteDifferenceError(stem, param, channel, t_end, rel_step), digits_tol)
      << stem << " d" << channel << "/d" << param << " (max |AD - FD| / max |FD|, relative step " << rel_step << ")";
}

TEST(Sensitivity, FlyballSpringStiffnessMatchesFiniteDifferences) {
  compareWithFiniteDifferences("a05-flyball-governor", "K", "q.hinge_left.angle", 2.0, 1e-4, 1e-5);
}
// The flyball's central differences are limited by the perturbed runs' integration noise from a
// relative step of 1e-4 down (their error no longer falls with the step: 2.5e-6, 1.2e-5, 7.4e-6
// and 1.4e-5 of scale at 3e-4, 1e-4, 3e-5 and 1e-5): AD within 3e-5 of every one of three steps
// and within 1e-5 of the best.
TEST(Sensitivity, FlyballDampingMatchesFiniteDifferences) {
  double best = 1.0;
  for (double step : {3e-4, 1e-4, 3e-5}) {
    const double e = finiteDifferenceError("a05-flyball-governor", "C", "q.slide.s", 2.0, step);
    EXPECT_LT(e, 3e-5) << "relative step " << step;
    best = std::min(best, e);
  }
  EXPECT_LT(best, 1e-5);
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

#include <random>

#include "engine/core/quiet_stderr.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {
namespace {

using test::coachFile;
using test::coachManeuver;

// AD on the coach (rtol 1e-9) against central differences of whole runs (equilibrium included).
// The differenced runs take rtol fd_rtol: through a transient, at 1e-9 their integration noise,
// divided by the step, scatters the differences by up to 1e-3 of the derivative (measured on ψc
// d/dl0_r, test_objectives.cpp), more than the comparison allows, so those take 1e-11.
void coachAgainstFiniteDifferences(const std::string& stem, double t_end, const std::string& param,
                                   const std::vector<std::string>& channels, double rel_step, double tol,
                                   double fd_rtol = 1e-11) {
  const Model m = loadModel(coachFile());
  const double b = m.parameters[static_cast<size_t>(m.findParameter(param))].value;
  test::coachSensitivityAgainstFiniteDifferences(stem, t_end, param, channels, rel_step * std::abs(b), tol, fd_rtol);
}

// The initial sensitivities of a run that starts in equilibrium (implicit function theorem on
// the equilibrium equations, exact Jacobians from ADOL-C) against differences of equilibria.
TEST(Sensitivity, CoachEquilibriumStateMatchesFiniteDifferences) {
  // The first 0.05 s only, the differenced equilibria at the AD run's tolerance.
  coachAgainstFiniteDifferences("step-steer", 0.05, "l0_f", {"q.chassis.z", "q.chassis.pitch", "q.upper_arm_fl.angle"},
                                1e-4, 1e-5, 1e-9);
  coachAgainstFiniteDifferences("step-steer", 0.05, "k_r", {"q.chassis.z", "q.chassis.pitch", "q.stab_rl.angle"}, 1e-4,
                                1e-5, 1e-9);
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

// Measuring points and whole-vehicle channels take the same AD path (vehicle_channels.hpp):
// the sprung mass's roll, the driver's lateral acceleration, the CG's, a rear seat's height.
TEST(Sensitivity, CoachMeasuringPointsMatchFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer", 1.6, "k_stab_f",
                                {"vehicle.sprung.roll", "point.driver_seat.ay", "vehicle.cg.ay", "point.rear_passenger.z"},
                                3e-3, 1e-4);
}

// The tires' relaxation states (step-steer-wheel.json relaxes the tires) enter the sensitivity
// equations like any other state: the front tire's transient slip angle, a_y and roll.
TEST(Sensitivity, CoachWithTireRelaxationMatchesFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer-wheel", 1.6, "k_stab_f", {"tire.fl.alpha", "vehicle.cg.ay", "q.chassis.roll"},
                                3e-3, 1e-4);
}

// Force elements' lengths and forces and the tires' aligning moments (the outputs a chassis
// engineer ranks on) take the same AD path: the front bar's torque, a front damper's force and
// a front air spring's length, the front-left tire's Mz.
TEST(Sensitivity, CoachForceElementsAndAligningMomentMatchFiniteDifferences) {
  coachAgainstFiniteDifferences("step-steer", 1.6, "k_stab_f", {"force.stab_f.force", "force.spring_fl.length", "tire.fl.mz"},
                                3e-3, 1e-4);
  // The damper's force against its own low-speed rebound coefficient (against k_stab_f its
  // derivative is 3e-3 N per N m/rad, and the differences scatter by 2e-4 of that).
  coachAgainstFiniteDifferences("step-steer", 1.6, "c1_f", {"force.damper_fl.force", "force.damper_rl_front.force"}, 3e-3,
                                1e-4);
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

// The coach assembled and in steady straight running at the maneuver's speed: a run's start.
void settleCoach(Data<double>& d, const Maneuver& man) {
  assemble(d);
  EquilibriumOptions eo;
  eo.speed = man.speed;
  solveEquilibrium(d, eo);
}

// The fixed-width forward types (Eigen's AutoDiffScalar, the default path's scalars) through the
// whole coach evaluation (position Newton, velocities, tires, dampers, mass matrix, Cholesky)
// against ADOL-C's traceless mode, at states along the bump run (tires on the bumps, dampers
// past their knees): every parameter seeded together with random state directions, the chunks
// of directions of each forward type (20 and 4 wide) against one traceless evaluation. They are the same
// derivatives of the same code, so they agree to rounding.
TEST(ForwardMode, CoachDerivativesMatchAdolcTraceless) {
  const Maneuver man = coachManeuver("speed-bumps", 1.2, 1e-8);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const auto sel = selectParameters(m, {"all"});
  const int np = static_cast<int>(sel.size());
  ASSERT_GT(np, kForwardDirections);  // the wide forward type needs two chunks
  Data<double> d(m);
  settleCoach(d, man);
  MultibodyOde ode(d, SolverOptions{});
  std::vector<double> y;
  ode.stateVector(y);
  const int n = static_cast<int>(y.size()), ni = static_cast<int>(d.part.indep.size());
  CvodesIntegrator cv(ode, man.integrator);
  cv.init(d.t, y.data(), 1.2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> dir(static_cast<size_t>(np), std::vector<double>(static_cast<size_t>(n)));
  for (auto& v : dir)
    for (double& x : v) x = u(rng);
  QuietStderr quiet;  // adtl::setNumDir warns on every call
  adtl::setNumDir(static_cast<size_t>(np));
  int states = 0;
  for (double t_check : {0.3, 0.75, 0.9, 1.1}) {
    while (cv.time() < t_check) cv.step();
    cv.interpolate(t_check, y.data());
    ode.evaluate(t_check, y.data());
    // Seeds: direction j = dir[j] on the state and the unit vector of parameter j.
    auto seedOf = [&](auto& a, auto& zi, auto& zdi, int c0, int cols) {
      using A = std::decay_t<decltype(zi[0])>;
      a.part = d.part;
      for (Eigen::Index k = 0; k < d.z.size(); ++k) {
        a.z(k) = d.z(k);
        a.zd(k) = d.zd(k);
      }
      zi.assign(static_cast<size_t>(ni), A(0.0));
      zdi.assign(static_cast<size_t>(ni), A(0.0));
      for (int i = 0; i < ni; ++i) {
        zi[static_cast<size_t>(i)] = d.z(d.part.indep[static_cast<size_t>(i)]);
        zdi[static_cast<size_t>(i)] = d.zd(d.part.indep[static_cast<size_t>(i)]);
        for (int jj = 0; jj < cols; ++jj) {
          setDerivative(zi[static_cast<size_t>(i)], jj, dir[static_cast<size_t>(c0 + jj)][static_cast<size_t>(i)]);
          setDerivative(zdi[static_cast<size_t>(i)], jj, dir[static_cast<size_t>(c0 + jj)][static_cast<size_t>(ni + i)]);
        }
      }
      for (Eigen::Index c = 0; c < d.xc.size(); ++c) {
        a.xc(c) = d.xc(c);
        for (int jj = 0; jj < cols; ++jj)
          setDerivative(a.xc(c), jj, dir[static_cast<size_t>(c0 + jj)][static_cast<size_t>(2 * ni + c)]);
      }
      for (size_t p = 0; p < a.params.size(); ++p) a.params[p] = d.params[p];
      for (int jj = 0; jj < cols; ++jj) setDerivative(a.params[static_cast<size_t>(sel[static_cast<size_t>(c0 + jj)])], jj, 1.0);
      resolveConstants(a);
    };
    Data<adtl::adouble> ta(m);
    std::vector<adtl::adouble> tzi, tzdi;
    seedOf(ta, tzi, tzdi, 0, np);
    evaluateMotion(ta, t_check, tzi.data(), tzdi.data());
    // Each forward width in chunks of its own size over every parameter: the wide type in two
    // chunks, the narrow one in six.
    auto compare = [&](auto tag, double& worst, double& scale) {
      using A = decltype(tag);
      const int w = ForwardAD<A>::directions();
      for (int c0 = 0; c0 < np; c0 += w) {
        const int cols = std::min(w, np - c0);
        Data<A> fa(m);
        std::vector<A> fzi, fzdi;
        seedOf(fa, fzi, fzdi, c0, cols);
        evaluateMotion(fa, t_check, fzi.data(), fzdi.data());
        for (int jj = 0; jj < cols; ++jj) {
          for (int i = 0; i < ni; ++i) {
            const double x = derivative(fa.zdd_i(i), jj), r = derivative(ta.zdd_i(i), c0 + jj);
            worst = std::max(worst, std::abs(x - r));
            scale = std::max(scale, std::abs(r));
          }
          for (Eigen::Index c = 0; c < d.xc.size(); ++c)
            worst = std::max(worst, std::abs(derivative(fa.xc_dot(c), jj) - derivative(ta.xc_dot(c), c0 + jj)));
        }
      }
    };
    double worst = 0, scale = 0, worst_narrow = 0, scale_narrow = 0;
    compare(Fwd(), worst, scale);
    compare(FwdNarrow(), worst_narrow, scale_narrow);
    EXPECT_EQ(scale_narrow, scale);
    EXPECT_LT(worst_narrow, 1e-10 * scale) << "narrow type at t = " << t_check << " s";
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(worst, 1e-10 * scale) << "at t = " << t_check << " s";
    ++states;
  }
  EXPECT_EQ(states, 4);
}

// The chunks of directions of the default path: the same sensitivities whichever chunk a
// parameter falls in. Every parameter of the coach but the hardpoints (21: two chunks) in one
// order and in the reverse order, through the front wheels' first bump. (A chunk that holds a
// differentiated hardpoint evaluates its hardpoints in the scalar type and its position
// derivatives by a correction instead of the implicit-function shortcut: other rounding, which
// the error test on the sensitivities turns into other steps (35932 against 36026 over the whole
// bump run), so the two orders then agree to the integration error only, which is large against
// the tiny sensitivities of knee_band or v22_r. The hardpoints are checked against differences in
// test_hardpoints.cpp.)
TEST(Sensitivity, ForwardChunksGiveTheSameSensitivitiesInAnyOrder) {
  const Maneuver man = coachManeuver("speed-bumps", 0.8, 1e-8);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  std::vector<int> sel;
  for (int p : selectParameters(m, {"all"}))
    if (m.parameters[static_cast<size_t>(p)].name.rfind("hp_", 0) != 0) sel.push_back(p);
  ASSERT_GT(sel.size(), static_cast<size_t>(kForwardDirections));
  const std::vector<int> rev(sel.rbegin(), sel.rend());
  const SensitivityResult a = simulateWithSensitivities(m, maneuverOptions(man), sel);
  const SensitivityResult b = simulateWithSensitivities(m, maneuverOptions(man), rev);
  ASSERT_EQ(a.names, b.names);
  int compared = 0;
  for (size_t j = 0; j < sel.size(); ++j)
    for (const char* ch : {"q.chassis.z", "qd.chassis.pitch", "vehicle.az", "tire.fl.fz"}) {
      const auto& x = *a.find(j, ch);
      const auto& y = *b.find(sel.size() - 1 - j, ch);
      double worst = 0, scale = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        worst = std::max(worst, std::abs(x[k] - y[k]));
        scale = std::max(scale, std::abs(x[k]));
      }
      if (scale == 0) continue;
      EXPECT_LT(worst, 1e-6 * scale) << ch << " d/d" << m.parameters[static_cast<size_t>(sel[j])].name;
      ++compared;
    }
  EXPECT_GT(compared, 40);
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

#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/optimization/objectives.hpp"

namespace camber {
namespace {

// Re-partitions during a sensitivity run: the sensitivities of all coordinates and rates at the
// change (the dependent ones from the AD position and velocity problems) give the new
// independent ones' (docs/sensitivity.md, "At a re-partition").

// The slider-crank started with the crank at 1 rad and the slider's rate given: the slider
// position is the independent coordinate at assembly, and as the crank nears the inner dead
// centre (θ = π, where ds/dθ = 0) the dependent block of Φ_z (crank and rod angles) degrades, so
// the run re-partitions onto the crank angle at t ≈ 0.2 s (once in 2 s).
Model sliderCrankOnItsSlider(const std::map<std::string, double>& overrides = {}) {
  std::ifstream f(test::benchmarkModel("slider-crank"));
  nlohmann::json doc = nlohmann::json::parse(f);
  for (auto& j : doc["joints"]) {
    if (j["name"] == "crank") {
      j["initial"] = {{"angle", 1.0}};
      j.erase("initial_rate");
    }
    if (j["name"] == "guide") j["initial_rate"] = {{"s", -1.0}};
  }
  return buildModel(doc, "slider-crank (slider independent)", overrides);
}

// Through a re-partition against central differences of plain runs: the AD run at rtol ad_rtol,
// the differences at fd_rtol (atol 1e-2 rtol both) with relative step rel_step. Errors relative
// to the largest difference over the run, over the coordinates that change roles and their rates.
void sliderCrankRemapAgainstFiniteDifferences(const std::string& param, double ad_rtol, double fd_rtol,
                                              double rel_step, double tol) {
  const Model m = sliderCrankOnItsSlider();
  const SensitivityResult r =
      simulateWithSensitivities(m, opts(2.0, 0.01, ad_rtol, 1e-2 * ad_rtol), selectParameters(m, {param}));
  ASSERT_GE(r.simulation.repartitions, 1);
  ASSERT_EQ(r.remap_times.size(), static_cast<size_t>(r.simulation.repartitions));
  const double t_remap = r.remap_times.front();
  EXPECT_GT(t_remap, 0.05);
  EXPECT_LT(t_remap, 1.0);
  EXPECT_LT(r.remap_mismatch, 1e-10);
  const SimulationOptions o = opts(2.0, 0.01, fd_rtol, 1e-2 * fd_rtol);
  const double b = m.parameters[static_cast<size_t>(m.findParameter(param))].value, h = rel_step * b;
  const SimulationResult rp = simulate(sliderCrankOnItsSlider({{param, b + h}}), o);
  const SimulationResult rm = simulate(sliderCrankOnItsSlider({{param, b - h}}), o);
  EXPECT_GE(rp.repartitions, 1);
  EXPECT_GE(rm.repartitions, 1);
  const auto& t = test::channel(r.simulation, "t");
  double worst_rel = 0, worst_rel_after = 0;
  // crank.angle: dependent before the re-partition, independent after; guide.s the other way.
  for (const char* ch : {"q.crank.angle", "qd.crank.angle", "q.guide.s", "qd.guide.s", "q.crankpin.angle",
                         "qd.crankpin.angle"}) {
    const auto& vp = test::channel(rp, ch);
    const auto& vm = test::channel(rm, ch);
    const auto* ad = r.find(0, ch);
    ASSERT_NE(ad, nullptr) << ch;
    ASSERT_EQ(ad->size(), vp.size());
    double worst = 0, scale = 0, worst_after = 0;
    for (size_t k = 0; k < vp.size(); ++k) {
      const double fd = (vp[k] - vm[k]) / (2 * h), err = std::abs((*ad)[k] - fd);
      worst = std::max(worst, err);
      scale = std::max(scale, std::abs(fd));
      if (t[k] > t_remap) worst_after = std::max(worst_after, err);
    }
    ASSERT_GT(scale, 0.0) << ch;
    EXPECT_LT(worst, tol * scale) << "d" << ch << "/d" << param << " (AD rtol " << ad_rtol << ", FD rtol " << fd_rtol
                                  << "): max |AD - FD| " << worst << " of max |FD| " << scale;
    worst_rel = std::max(worst_rel, worst / scale);
    worst_rel_after = std::max(worst_rel_after, worst_after / scale);
  }
  std::printf("  d/d%s, AD rtol %.0e, FD rtol %.0e step %.0e: re-partition at %.4f s, max |AD - FD| / max |FD| "
              "%.2e (after the re-partition %.2e), mapping check %.1e\n",
              param.c_str(), ad_rtol, fd_rtol, rel_step, t_remap, worst_rel, worst_rel_after, r.remap_mismatch);
}

// Central differences of this mechanism need tight runs: its state errors grow fast while the
// slider is independent near the dead centre (two runs at rtol 1e-11 part by 7e-8 rad in 2 s), so
// differences at rtol 1e-10 … 1e-11 carry 1.5e-5 … 8e-5 of noise at any step. At rtol 1e-12 and
// 1e-13 with a relative step 1e-3 they agree with AD to 2.5e-6 (truncation); the AD runs at
// looser tolerances (1e-9, 1e-11) are compared with the differences of rtol 1e-12 runs.
TEST(Sensitivity, SliderCrankRepartitionMatchesFiniteDifferences) {
  for (const std::string p : {"I_fly", "m_slider"}) {
    sliderCrankRemapAgainstFiniteDifferences(p, 1e-12, 1e-12, 1e-3, 1e-5);
    sliderCrankRemapAgainstFiniteDifferences(p, 1e-13, 1e-13, 1e-3, 1e-5);
    sliderCrankRemapAgainstFiniteDifferences(p, 1e-11, 1e-12, 1e-3, 1e-5);
    sliderCrankRemapAgainstFiniteDifferences(p, 1e-9, 1e-12, 1e-3, 1e-5);
  }
}

// Every way of differentiating the right-hand side goes through the re-partition the same way
// (the tape is recorded again on the new partition). The re-partition is taken when rcond(Φ_d)
// falls to half its value at choice (t ≈ 0.16 s): with the default tenth the tape's replays,
// whose position Newton starts from the recorded configuration, lose accuracy in the
// near-singular stretch before it and the tape drifts by up to 2.3e-5 of the scale from the
// traceless run (7e-7 with the earlier re-partition, 4e-7 on the benchmark slider-crank).
TEST(Sensitivity, SliderCrankRepartitionSameForEveryMethod) {
  const Model m = sliderCrankOnItsSlider();
  const auto sel = selectParameters(m, {"I_fly", "m_slider"});
  SimulationOptions o = opts(1.0, 0.01, 1e-10, 1e-12);
  o.repartition_ratio = 0.5;
  const SensitivityResult a = simulateWithSensitivities(m, o, sel, SensitivityMethod::ImplicitDynamics);
  const SensitivityResult b = simulateWithSensitivities(m, o, sel, SensitivityMethod::FullAD);
  const SensitivityResult c = simulateWithSensitivities(m, o, sel, SensitivityMethod::Tape);
  for (const SensitivityResult* r : {&a, &b, &c}) EXPECT_GE(r->simulation.repartitions, 1);
  EXPECT_GT(c.tapes, 1);
  ASSERT_EQ(a.names, b.names);
  ASSERT_EQ(a.names, c.names);
  double worst_full = 0, worst_tape = 0;
  for (size_t j = 0; j < sel.size(); ++j)
    for (const char* ch : {"q.crank.angle", "qd.crank.angle", "qdd.crank.angle", "q.guide.s", "qdd.guide.s"}) {
      const auto& x = *a.find(j, ch);
      double scale = 0, dfull = 0, dtape = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        scale = std::max(scale, std::abs(x[k]));
        dfull = std::max(dfull, std::abs((*b.find(j, ch))[k] - x[k]));
        dtape = std::max(dtape, std::abs((*c.find(j, ch))[k] - x[k]));
      }
      EXPECT_GT(scale, 0.0) << ch;
      EXPECT_LT(dfull, 1e-7 * scale) << "FullAD " << ch << " d/d" << m.parameters[static_cast<size_t>(sel[j])].name;
      EXPECT_LT(dtape, 5e-6 * scale) << "Tape " << ch << " d/d" << m.parameters[static_cast<size_t>(sel[j])].name;
      worst_full = std::max(worst_full, dfull / scale);
      worst_tape = std::max(worst_tape, dtape / scale);
    }
  std::printf("  re-partition at %.4f s; FullAD and Tape against the default to %.1e and %.1e of the scale\n",
              a.remap_times.front(), worst_full, worst_tape);
}

// The coach with short rear air springs (l0_r = 0.135 m, l0_f = 0.30 m): in the step steer the
// rear axle leaves the road at t ≈ 2 s and, hanging on its links, brings the rear axle's
// dependent block to a singular configuration: the run re-partitions at t ≈ 2.13 s, and fails
// there without it (rcond(Φ_d) 3e-8). Re-partitioning earlier (when rcond(Φ_d) falls below 0.5
// instead of 0.1 of its value at choice) maps the sensitivities at a different time and onto a
// different state; if the mapping is exact the runs agree to the integration error.
TEST(Sensitivity, CoachRepartitionTimeDoesNotChangeSensitivities) {
  const Maneuver man = coachManeuver("step-steer", 2.4, 1e-9);
  const Model m = applyManeuver(loadModel(coachFile(), {{"l0_f", 0.30}, {"l0_r", 0.135}}), man);
  const auto sel = selectParameters(m, {"l0_f", "l0_r"});
  SimulationOptions o = maneuverOptions(man);
  const SensitivityResult a = simulateWithSensitivities(m, o, sel);
  o.repartition_ratio = 0.5;
  const SensitivityResult b = simulateWithSensitivities(m, o, sel);
  ASSERT_GE(a.simulation.repartitions, 1) << "this coach design no longer re-partitions: choose another";
  ASSERT_GE(b.simulation.repartitions, 1);
  EXPECT_GT(a.remap_times.front() - b.remap_times.front(), 0.02);
  EXPECT_LT(a.remap_mismatch, 1e-9);
  EXPECT_LT(b.remap_mismatch, 1e-9);
  ASSERT_EQ(a.names, b.names);
  double worst_rel = 0;
  for (size_t j = 0; j < sel.size(); ++j)
    for (const char* ch : {"q.chassis.z", "q.chassis.roll", "qd.chassis.pitch", "qdd.chassis.z", "vehicle.ay",
                           "q.stab_rl.angle", "q.lower_link_front_rl.angle1", "tire.rr_outer.fz", "tire.fl.grip"}) {
      const auto& x = *a.find(j, ch);
      const auto& y = *b.find(j, ch);
      double worst = 0, scale = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        worst = std::max(worst, std::abs(x[k] - y[k]));
        scale = std::max(scale, std::abs(y[k]));
      }
      EXPECT_GT(scale, 0.0) << ch;
      EXPECT_LT(worst, 1e-6 * scale) << ch << " d/d" << m.parameters[static_cast<size_t>(sel[j])].name;
      worst_rel = std::max(worst_rel, worst / scale);
    }
  std::printf("  re-partitions at %.4f s and %.4f s: sensitivities agree to %.2e of their scale\n",
              a.remap_times.front(), b.remap_times.front(), worst_rel);
}

// A design where gradient evaluations used to stop with "the coordinate partition had to change
// during a sensitivity run": l0_f = 0.19 m (short front air springs; the front wheels hop from
// t ≈ 3.1 s and the front suspension re-partitions three times from t ≈ 3.2 s). At the
// maneuver's tolerances the gradient run now completes.
TEST(Sensitivity, CoachGradientRunThroughRepartitionsCompletes) {
  const Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json");
  const Model m = applyManeuver(loadModel(coachFile(), {{"l0_f", 0.19}, {"l0_r", 0.2109}}), man);
  const auto sel = selectParameters(m, {"l0_f", "l0_r"});
  const SensitivityResult r = simulateWithSensitivities(m, maneuverOptions(man), sel);
  EXPECT_GE(r.simulation.repartitions, 1);
  EXPECT_LT(r.remap_mismatch, 1e-9);
  const Evaluation ev = evaluateRun(m, man, r.simulation, &r);
  for (const Criterion* c : {&ev.objective, &ev.grip, &ev.contact})
    for (double g : c->gradient) EXPECT_TRUE(std::isfinite(g)) << c->name;
}

// The design the optimizer reported failing (l0_f = 0.2068 m, l0_r = 0.2109 m): objective and
// constraint gradients against central differences (relative step 1e-3, bound 2e-4; measured
// 1e-6 … 2.3e-5). At rtol 1e-11: at the 1e-9 of tests/test_objectives.cpp the runs' own error
// (2e-6 of a_y against a 1e-11 run, different in each of the two runs) made the differences
// wander from 2e-5 to 1e-3 as the step sequences changed. With the current engine that design
// does not re-partition (the ones that do are above); the test keeps it as the optimizer's case.
TEST(Sensitivity, CoachOptimizerDesignGradientMatchesFiniteDifferences) {
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json");
  man.t_end = 2.6;
  man.integrator.rtol = 1e-11;
  man.integrator.atol = 1e-13;
  const std::map<std::string, double> design{{"l0_f", 0.2068}, {"l0_r", 0.2109}};
  const Model m = applyManeuver(loadModel(coachFile(), design), man);
  const std::vector<std::string> names{"l0_f", "l0_r"};
  const auto sel = selectParameters(m, names);
  const Evaluation ad = evaluateManeuver(m, man, sel);
  for (size_t j = 0; j < names.size(); ++j) {
    const double b = design.at(names[j]), h = 1e-3 * b;
    auto at = [&](double v) {
      std::map<std::string, double> d = design;
      d[names[j]] = v;
      return evaluateManeuver(applyManeuver(loadModel(coachFile(), d), man), man, {});
    };
    const Evaluation ep = at(b + h), em = at(b - h);
    const std::pair<const Criterion*, double> rows[] = {
        {&ad.objective, (ep.objective.value - em.objective.value) / (2 * h)},
        {&ad.grip, (ep.grip.value - em.grip.value) / (2 * h)},
        {&ad.contact, (ep.contact.value - em.contact.value) / (2 * h)}};
    for (const auto& [c, fd] : rows) {
      EXPECT_NEAR(c->gradient[j], fd, 2e-4 * std::abs(fd) + 1e-12) << c->name << " d/d" << names[j];
      std::printf("  %s d/d%s: AD %.8g FD %.8g (relative difference %.1e)\n", c->name.c_str(), names[j].c_str(),
                  c->gradient[j], fd, std::abs(c->gradient[j] - fd) / std::abs(fd));
    }
  }
}

}  // namespace
}  // namespace camber

#include "engine/sensitivity/taped_rhs.hpp"

namespace camber {
namespace {

// The tape's reverse sweep (TapedRhs::gradient: λᵀ [∂f/∂y, ∂f/∂b] in one fos_reverse, what an
// adjoint method needs) against its vector forward replay (the columns of ∂f/∂y and ∂f/∂b,
// checked against the traceless default by TapeEqualsTraceless), for several weight vectors,
// with every parameter of the coach, at two states: each taped there. At the second state the
// first tape is rejected by both the sweep and the replay alike: a comparison on the tape
// changes (rc < 0) even for a motion of 1e-6 s along ẏ there (measured), so a reverse sweep
// cannot count on reusing a tape from one state of a backward integration to the next.
TEST(Sensitivity, TapeReverseSweepEqualsForwardReplay) {
  const Maneuver man = coachManeuver("step-steer", 0.5, 1e-9);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const std::vector<int> params = selectParameters(m, {"all"});
  Data<double> d(m);
  settleCoach(d, man);
  MultibodyOde ode(d, SolverOptions{});
  std::vector<double> y;
  ode.stateVector(y);
  const size_t n = y.size(), np = params.size(), ni = d.part.indep.size();
  // Away from equilibrium, where every damper sits on its breakpoint v = 0 (a knife edge for
  // any branch test): the rates moved by up to 0.02 m/s (rad/s).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (size_t k = ni; k < 2 * ni; ++k) y[k] += 0.02 * u(rng);
  std::vector<double> f(n);
  ode.rhs(0.0, y.data(), f.data());
  TapedRhs tape(m, params, 11);
  tape.record(d, 0.0);
  // Forward replay: columns of ∂f/∂y (unit seeds, in chunks of at most np directions: the tape's
  // workspace width) and of ∂f/∂b (parameter seeds).
  auto forwardColumns = [&](TapedRhs& t, const std::vector<double>& at, const std::vector<double>& fat) {
    std::vector<std::vector<double>> cols(n + np, std::vector<double>(n, 0.0));
    // State chunks over [0, n), then one chunk of the np parameter columns.
    for (size_t c0 = 0; c0 < n + np; c0 = c0 < n ? std::min(c0 + np, n) : n + np) {
      const bool params_chunk = c0 >= n;
      const size_t cols_here = params_chunk ? np : std::min(np, n - c0);
      std::vector<std::vector<double>> s(cols_here, std::vector<double>(n, 0.0));
      std::vector<const double*> sp;
      std::vector<double*> op;
      for (size_t c = 0; c < cols_here; ++c) {
        if (!params_chunk) s[c][c0 + c] = 1.0;
        sp.push_back(s[c].data());
        op.push_back(cols[c0 + c].data());
      }
      EXPECT_TRUE(t.replay(at.data(), fat.data(), sp.data(), params_chunk, op.data(), static_cast<int>(cols_here)));
    }
    return cols;
  };
  auto compare = [&](TapedRhs& t, const std::vector<double>& at, const std::vector<double>& fat, const char* where) {
    const auto cols = forwardColumns(t, at, fat);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> lambda(n);
      for (double& l : lambda) l = u(rng);
      std::vector<double> g(n + np);
      ASSERT_TRUE(t.gradient(at.data(), fat.data(), lambda.data(), g.data())) << where;
      double worst = 0, scale = 0;
      for (size_t c = 0; c < n + np; ++c) {
        double ref = 0;
        for (size_t k = 0; k < n; ++k) ref += lambda[k] * cols[c][k];
        worst = std::max(worst, std::abs(g[c] - ref));
        scale = std::max(scale, std::abs(ref));
      }
      EXPECT_GT(scale, 0.0);
      EXPECT_LT(worst, 1e-11 * scale) << where << ", trial " << trial << ": " << worst << " of " << scale;
    }
  };
  compare(tape, y, f, "recorded state");
  std::vector<double> y2(n), f2(n);
  for (size_t k = 0; k < n; ++k) y2[k] = y[k] + 1e-3 * f[k];
  ode.rhs(0.0, y2.data(), f2.data());
  std::vector<double> lambda(n, 1.0), g(n + np), s0(n, 0.0), out(n);
  const double* sp = s0.data();
  double* op = out.data();
  const bool replayed = tape.replay(y2.data(), f2.data(), &sp, true, &op, 1);
  EXPECT_EQ(tape.gradient(y2.data(), f2.data(), lambda.data(), g.data()), replayed);
  TapedRhs second(m, params, 12);
  second.record(d, 0.0);  // d holds the double evaluation at y2
  compare(second, y2, f2, "moved state");
}

}  // namespace
}  // namespace camber
