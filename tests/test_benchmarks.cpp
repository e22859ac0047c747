// The validation mechanisms of models/benchmarks (IFToMM library problems and analytic cases):
// each run is checked against a reference solution or an invariant of the physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/core/errors.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

using test::benchmarkModel;
using test::channel;
using test::maxDeviation;

SimulationOptions runOptions(double t_end, double dt, double rtol, double atol) {
  SimulationOptions o;
  o.t_end = t_end;
  o.dt_out = dt;
  o.integrator.rtol = rtol;
  o.integrator.atol = atol;
  return o;
}

// Half-period from successive zero crossings of a sampled signal (linear interpolation).
std::vector<double> zeroCrossings(const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<double> out;
  for (size_t i = 1; i < v.size(); ++i)
    if ((v[i - 1] < 0) != (v[i] < 0)) out.push_back(t[i - 1] + (t[i] - t[i - 1]) * v[i - 1] / (v[i - 1] - v[i]));
  return out;
}

double pendulumPeriod(double L, double g, double theta0) {
  return 4.0 * std::sqrt(L / g) * std::comp_ellint_1(std::sin(theta0 / 2));
}

TEST(A01Pendulum, PeriodMatchesEllipticIntegral) {
  const Model m = loadModel(benchmarkModel("a01-pendulum"));
  const SimulationResult r = simulate(m, runOptions(10.0, 1e-3, 1e-10, 1e-12));
  const double T = pendulumPeriod(1.0, 9.81, M_PI / 2);
  EXPECT_NEAR(T, 2.36783, 2e-5);  // the benchmark's published (rounded) value
  // The rate changes sign at each turning point: half a period apart.
  const auto zc = zeroCrossings(channel(r, "t"), channel(r, "qd.pivot.angle"));
  ASSERT_GE(zc.size(), 6u);
  const double measured = 2.0 * (zc.back() - zc.front()) / static_cast<double>(zc.size() - 1);
  EXPECT_NEAR(measured, T, 1e-6 * T);
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e-6);
}

TEST(A01Pendulum, PeriodScalesWithParameterLength) {
  const Model m = loadModel(benchmarkModel("a01-pendulum"), {{"L", 2.5}});
  const SimulationResult r = simulate(m, runOptions(10.0, 1e-3, 1e-10, 1e-12));
  const auto zc = zeroCrossings(channel(r, "t"), channel(r, "qd.pivot.angle"));
  ASSERT_GE(zc.size(), 3u);
  const double measured = 2.0 * (zc.back() - zc.front()) / static_cast<double>(zc.size() - 1);
  EXPECT_NEAR(measured, pendulumPeriod(2.5, 9.81, M_PI / 2), 1e-5);
}

// The library's long run: 2000 s, mass position within 1e-3 m. After a whole number of exact
// periods the mass must be back at its release point (1, 0, 0).
TEST(A01Pendulum, LongRun2000s) {
  const Model m = loadModel(benchmarkModel("a01-pendulum"));
  const double T = pendulumPeriod(1.0, 9.81, M_PI / 2);
  const double periods = std::floor(2000.0 / T);
  const SimulationResult r = simulate(m, runOptions(periods * T, 0.5, 1e-10, 1e-12));
  const double x = channel(r, "pos.bob.x").back(), y = channel(r, "pos.bob.y").back();
  EXPECT_LT(std::hypot(x - 1.0, y), 1e-3) << "after " << periods << " periods";
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e-4);
}

// A02: passes the singular horizontal position many times; the parallelogram branch must be
// kept (every vertical rod at the same angle), energy constant, closure satisfied.
void checkFourBar(const std::string& stem, int N, double t_end, double rtol, double atol, double energy_tol) {
  const Model m = loadModel(benchmarkModel(stem));
  const SimulationResult r = simulate(m, runOptions(t_end, 0.01, rtol, atol));
  EXPECT_EQ(r.info.dof(), 1);
  const auto& th0 = channel(r, "q.pin0.angle");
  // Several full turns: the horizontal (singular) positions at -pi/2 - k pi were crossed.
  const double turned = -(th0.back() - th0.front());
  EXPECT_GT(turned, 4 * M_PI);
  for (int i = 1; i <= N; ++i) {
    const auto& thi = channel(r, "q.pin" + std::to_string(i) + ".angle");
    double dev = 0;
    for (size_t k = 0; k < thi.size(); ++k) dev = std::max(dev, std::abs(thi[k] - th0[k]));
    EXPECT_LT(dev, 1e-6) << "rod " << i << " left the parallelogram branch";
  }
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), energy_tol);
  EXPECT_LT(r.max_position_residual, 1e-9);
  // Periodic motion: B0's speed |θ̇| at every upright passage equals the initial 1 rad/s.
  const auto& t = channel(r, "t");
  const auto& w = channel(r, "qd.pin0.angle");
  int passages = 0;
  for (size_t k = 1; k < th0.size(); ++k) {
    const double a = std::fmod(th0[k - 1], 2 * M_PI), b = std::fmod(th0[k], 2 * M_PI);
    if (k > 1 && a > -1e-9 && b <= -1e-9) continue;
    if (std::floor(th0[k - 1] / (2 * M_PI)) != std::floor(th0[k] / (2 * M_PI))) {
      EXPECT_NEAR(std::abs(w[k]), 1.0, 0.05) << "at t = " << t[k];
      ++passages;
    }
  }
  EXPECT_GE(passages, 1);
}

TEST(A02FourBar, N2PassesSingularPositions) { checkFourBar("a02-four-bar-n2", 2, 10.0, 1e-9, 1e-11, 1e-4); }
TEST(A02FourBar, N40PassesSingularPositions) { checkFourBar("a02-four-bar-n40", 40, 20.0, 1e-8, 1e-10, 2e-2); }

// θ(T) of θ̈ = f(θ) from (θ0, θ̇0) by classical Runge–Kutta at h = T / 4e5.
template <class F>
double rk4Angle(F f, double th, double w, double T) {
  const int n = 400000;
  const double h = T / n;
  for (int k = 0; k < n; ++k) {
    const double k1t = w, k1w = f(th);
    const double k2t = w + 0.5 * h * k1w, k2w = f(th + 0.5 * h * k1t);
    const double k3t = w + 0.5 * h * k2w, k3w = f(th + 0.5 * h * k2t);
    const double k4t = w + h * k3w, k4w = f(th + h * k3t);
    th += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  return th;
}

// The exact motion of A02 on its parallelogram branch: the chain turns as one pendulum,
// I θ̈ = A sin θ with I = (N + 1)/3 + N (rods about their pivots, couplers translating) and
// A = g ((N + 1)/2 + N), from θ = 0, θ̇ = -1 rad/s; by classical Runge–Kutta with a step far
// below any error of interest (h = T / 4e5: global error below 1e-11 rad over 20 s).
double fourBarCrank(int N, double T) {
  const double A = 9.81 * ((N + 1) * 0.5 + N), I = (N + 1) / 3.0 + N;
  return rk4Angle([&](double th) { return A / I * std::sin(th); }, 0.0, -1.0, T);
}

// Issue 12: at every tolerance and step limit, the run either follows the exact motion (the
// crank angle at the end, the energy) with an error that falls with the tolerance, or stops
// with a NumericalError; it never returns a wrong motion. What bounds the error: CVODES on the
// exact 1-DOF equation itself (docs/benchmarks.md, "Error against tolerance": A02 N = 40 reduced
// to I θ̈ = A sin θ) ends up to 1.6e4 x the tolerance off after 20 s (the pendulum's phase error
// grows with every turn); the multibody runs, singular-position passes included, measure within
// 6e4 x. The bounds: 2e5 x the tolerance for the crank, 1e4 x tolerance x E0 for the energy.
void sweepFourBar(const std::string& stem, int N, double T, const std::vector<double>& tols,
                  const std::vector<double>& max_steps) {
  const Model m = loadModel(benchmarkModel(stem));
  const double exact = fourBarCrank(N, T);
  int failures = 0, runs = 0;
  double prev_err = -1;
  for (double max_step : max_steps) {
    for (double tol : tols) {
      SimulationOptions o = runOptions(T, 0.01, tol, tol);
      o.integrator.max_step = max_step;
      ++runs;
      try {
        const SimulationResult r = simulate(m, o);
        const double err = std::abs(channel(r, "q.pin0.angle").back() - exact);
        const auto& E = channel(r, "energy.total");
        EXPECT_LT(err, 2e5 * tol) << stem << " rtol = atol = " << tol << ", max step " << max_step;
        EXPECT_LT(maxDeviation(E), 1e4 * tol * std::abs(E.front())) << stem << " rtol = atol = " << tol;
        // Every pass of the rods through the horizontal (θ = π/2 + kπ: θ is the crank's angle from
        // the vertical, gravity torque A sin θ) is a singular position, each passed on the
        // augmented Lagrangian path: at least one singular pass per crossing.
        const auto& th = channel(r, "q.pin0.angle");
        long crossings = 0;
        for (size_t k = 1; k < th.size(); ++k)
          crossings += std::floor((th[k] - M_PI / 2) / M_PI) != std::floor((th[k - 1] - M_PI / 2) / M_PI);
        EXPECT_GE(crossings, 2 * static_cast<long>(T / 2.5)) << stem;  // it turns: several half-turns in T
        EXPECT_GE(r.singular_passes, crossings) << "the horizontal positions are passed on the augmented Lagrangian path ("
                                                << stem << " rtol = atol = " << tol << ", max step " << max_step << ")";
        EXPECT_LT(r.max_position_residual, 1e-9);
        // Error control below 1e-8: the error at a tighter tolerance stays within 30 × the
        // largest error of the looser ones at or below 1e-8. (Not of the previous one alone: the
        // phase error after the singular passes scatters by 100× between neighbouring
        // tolerances, e.g. 8.2e-7, 7.6e-9, 2.7e-7 rad at 1e-9, 5e-10, 1e-10 on N = 2.)
        if (max_step == 0 && prev_err >= 0 && tol <= 1e-8) {
          EXPECT_LT(err, 30 * prev_err) << "no error control below 1e-8 at " << tol;
        }
        if (max_step == 0 && tol <= 1e-8) prev_err = std::max(prev_err, err);
      } catch (const NumericalError& e) {
        ++failures;  // allowed: a clear failure with the time and the cause
        EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos);
      }
    }
  }
  EXPECT_LE(failures, runs / 4) << "most settings must give the motion";
}

TEST(A02FourBar, N2AtEveryToleranceRightMotionOrClearFailure) {
  sweepFourBar("a02-four-bar-n2", 2, 10.0, {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1.5e-8, 5e-9, 1e-9, 5e-10, 1e-10}, {0.0, 0.002});
}
TEST(A02FourBar, N40AtEveryToleranceRightMotionOrClearFailure) {
  // (81 coordinates and 200 constraint rows: a few settings, the range from loose to fine.)
  sweepFourBar("a02-four-bar-n40", 40, 20.0, {1e-4, 1e-6, 1e-8, 1e-10}, {0.0});
  sweepFourBar("a02-four-bar-n40", 40, 20.0, {1e-7}, {0.002});
}

std::map<std::string, double> endCoordinates(const SimulationResult& r) {
  std::map<std::string, double> out;
  for (const Channel& c : r.channels)
    if (c.name.rfind("q.", 0) == 0) out[c.name] = c.values.back();
  return out;
}

// Error against tolerance on the mechanisms without singular positions, at every rtol = atol
// from 1e-4 to 1e-10 and with and without a step limit: every run ends within 1e5 x the
// tolerance of the reference in every coordinate (the amplification measured on the reduced
// A02 equation above is 1.6e4), conserves energy within 1e4 x tolerance x its scale, and four
// decades of tolerance (1e-6 to 1e-10) buy at least two decades of error. No run may fail.
void sweepAgainstReference(const std::string& stem, double T, const std::map<std::string, double>& reference) {
  const Model m = loadModel(benchmarkModel(stem));
  for (double max_step : {0.0, 0.002}) {
    double err6 = -1, err10 = -1;
    for (double tol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      SimulationOptions o = runOptions(T, 0.01, tol, tol);
      o.integrator.max_step = max_step;
      const SimulationResult r = simulate(m, o);
      const auto end = endCoordinates(r);
      ASSERT_EQ(end.size(), reference.size());
      double err = 0;
      for (const auto& [name, value] : reference) err = std::max(err, std::abs(end.at(name) - value));
      const auto& K = channel(r, "energy.kinetic");
      const double scale = std::max(std::abs(channel(r, "energy.total").front()), *std::max_element(K.begin(), K.end()));
      EXPECT_LT(err, 1e5 * tol) << stem << " rtol = atol = " << tol << ", max step " << max_step;
      EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e4 * tol * scale) << stem << " rtol = atol = " << tol;
      if (tol == 1e-6) err6 = err;
      if (tol == 1e-10) err10 = err;
    }
    // (With --max-step the loose tolerances are far more accurate than asked: the step limit,
    // not the tolerance, sets their error.)
    if (max_step == 0) {
      EXPECT_LT(err10, 1e-2 * err6) << stem << ": the error does not fall with the tolerance";
    }
  }
}

TEST(A01Pendulum, ErrorFallsWithTheToleranceAgainstExactMotion) {
  // Point mass on a 1 m rod from the horizontal at rest: θ̈ = -g cos θ.
  const double th = rk4Angle([](double a) { return -9.81 * std::cos(a); }, 0.0, 0.0, 10.0);
  sweepAgainstReference("a01-pendulum", 10.0, {{"q.pivot.angle", th}});
}

TEST(SliderCrank, ErrorFallsWithTheTolerance) {
  const Model m = loadModel(benchmarkModel("slider-crank"));
  sweepAgainstReference("slider-crank", 10.0, endCoordinates(simulate(m, runOptions(10.0, 0.01, 1e-13, 1e-13))));
}

// The flywheel turns 15 times in 10 s (96 rad): a relative tolerance on |angle| would allow
// 1e-8 rad per step at rtol 1e-10, and the error stopped falling at 1.6e-6 rad (1.6e4 x). With the
// angle's magnitude capped at 1 rad in the error weights (docs/formulation.md, "What a tolerance
// means") the fine tolerances keep paying off.
TEST(SliderCrank, AngleErrorWeightsDoNotLoosenWithTheTurns) {
  const Model m = loadModel(benchmarkModel("slider-crank"));
  const auto ref = endCoordinates(simulate(m, runOptions(10.0, 0.01, 1e-13, 1e-13)));
  for (double tol : {1e-10, 1e-11}) {
    const auto end = endCoordinates(simulate(m, runOptions(10.0, 0.01, tol, tol)));
    EXPECT_GT(ref.at("q.crank.angle"), 90.0);
    EXPECT_LT(std::abs(end.at("q.crank.angle") - ref.at("q.crank.angle")), 2e3 * tol) << "rtol = atol = " << tol;
  }
}

TEST(A04Bricard, ErrorFallsWithTheTolerance) {
  const Model m = loadModel(benchmarkModel("a04-bricard"));
  sweepAgainstReference("a04-bricard", 10.0, endCoordinates(simulate(m, runOptions(10.0, 0.01, 1e-12, 1e-12))));
}

TEST(A04Bricard, OneDegreeOfFreedomAndMoves) {
  const Model m = loadModel(benchmarkModel("a04-bricard"));
  const SimulationResult r = simulate(m, runOptions(10.0, 0.01, 1e-9, 1e-11));
  EXPECT_EQ(r.info.coordinates, 5);
  EXPECT_EQ(r.info.constraint_rows, 5);
  EXPECT_EQ(r.info.rank, 4);  // Grübler counts 0 DOF; one closure equation is redundant
  EXPECT_EQ(r.info.dof(), 1);
  const auto& a = channel(r, "q.J0.angle");
  EXPECT_GT(*std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end()), 0.5);
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e-5);
  EXPECT_LT(r.max_position_residual, 1e-9);
}

TEST(A05FlyballGovernor, StiffProblemTakesLargeSteps) {
  const Model m = loadModel(benchmarkModel("a05-flyball-governor"));
  const SimulationResult r = simulate(m, runOptions(10.0, 0.01, 1e-6, 1e-8));
  // Explicit stability would need h < 2/λ with λ ≈ C / m_slider ≈ 1.3e4 1/s (≈ 1.5e-4 s,
  // > 6e4 steps for 10 s). The implicit BDF run must need far fewer.
  const double lambda = 4e4 / 3.0;
  const double explicit_steps = 10.0 / (2.0 / lambda);
  EXPECT_LT(static_cast<double>(r.stats.steps), explicit_steps / 10.0) << r.stats.steps << " steps";
  // The shaft keeps spinning (no torque about the vertical axis: angular momentum conserved).
  EXPECT_LT(maxDeviation(channel(r, "momentum.angular.z")), 1e-3 * std::abs(channel(r, "momentum.angular.z").front()));
  // Damping dissipates: energy never increases by more than the tolerance.
  const auto& E = channel(r, "energy.total");
  for (size_t k = 1; k < E.size(); ++k) EXPECT_LE(E[k], E[k - 1] + 1e-3 * std::abs(E[0]));
}

TEST(SliderCrank, ClosureAndEnergy) {
  const Model m = loadModel(benchmarkModel("slider-crank"));
  const SimulationResult r = simulate(m, runOptions(10.0, 0.005, 1e-9, 1e-11));
  EXPECT_EQ(r.info.dof(), 1);
  EXPECT_LT(r.max_position_residual, 1e-9);
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e-5);
  // The slider stays on its guide and between the dead centres 0.3 and 0.5 m... measured
  // along x (crank 0.1 m, rod 0.3 m).
  const auto& s = channel(r, "pos.slider.x");
  EXPECT_NEAR(*std::max_element(s.begin(), s.end()), 0.4, 1e-3);
  EXPECT_NEAR(*std::min_element(s.begin(), s.end()), 0.2, 1e-3);
}

// The branch check of an accepted step (MultibodyOde::branchCheck): a smooth motion leaves a
// third-order remainder; the position problem converged on the other assembly (the rod flipped
// over, the slider on the far side of the crank) leaves one of the size of the gap.
TEST(SliderCrank, BranchCheckSeesTheOtherAssembly) {
  const Model m = loadModel(benchmarkModel("slider-crank"));
  int rod = -1;
  for (int k = 0; k < m.nq(); ++k)
    if (m.coordName(k) == "crankpin.angle") rod = k;
  ASSERT_GE(rod, 0);
  for (double h : {1e-3, 1e-2, 3e-2}) {
    Data<double> d(m);
    assemble(d);
    ASSERT_TRUE(std::find(d.part.dep.begin(), d.part.dep.end(), rod) != d.part.dep.end());
    MultibodyOde ode(d, SolverOptions{});
    const VecX<double> z0 = d.z, zd0 = d.zd;
    // The independent coordinates advanced along their rate: the dependent ones follow on the
    // same branch, within the trapezoidal remainder z⃛ h³ / 12 (crank at 10 rad/s), far below
    // their motion in the step.
    std::vector<double> y;
    ode.stateVector(y);
    const size_t ni = d.part.indep.size();
    for (size_t i = 0; i < ni; ++i) y[i] += y[ni + i] * h;
    ode.kinematics(h, y.data());
    EXPECT_EQ(ode.branchCheck().coord, -1) << "h = " << h;
    double smooth = 0;
    for (int k : d.part.dep)
      smooth = std::max(smooth, std::abs(d.z(k) - z0(k) - 0.5 * (zd0(k) + d.zd(k)) * h));
    EXPECT_LT(smooth, 2.0 * std::pow(10.0 * h, 3)) << "h = " << h;
    EXPECT_GT(smooth, 0.0) << "h = " << h;
    // The same independent state, the position problem started on the mirrored rod: the slider
    // on the far side of the crank.
    d.z(rod) += M_PI;
    solvePosition(d, h, SolverOptions{});
    solveVelocity(d);
    const MultibodyOde::BranchCheck flipped = ode.branchCheck();
    EXPECT_GE(flipped.coord, 0) << "h = " << h;
    EXPECT_GT(flipped.remainder, 1.0) << "h = " << h;
    EXPECT_GT(flipped.remainder, flipped.motion) << "h = " << h;
  }
}

// At rtol = atol = 0.1 the slider-crank's steps grow until the predictor of one lands nearer the
// other assembly: the position problem flips the rod over at t = 2.46 s (the slider 0.34 m away
// from the step's motion). The run stops with the cause instead of returning that motion.
TEST(SliderCrank, LooseToleranceBranchChangeIsAFailure) {
  const Model m = loadModel(benchmarkModel("slider-crank"));
  try {
    simulate(m, runOptions(10.0, 0.01, 0.1, 0.1));
    FAIL() << "the run returned a motion after changing its assembly branch";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("changed its assembly branch"), std::string::npos) << e.what();
    // Named: one of the two dependent coordinates, the rod's angle or the slider's position.
    const std::string what = e.what();
    EXPECT_TRUE(what.find("crankpin.angle") != std::string::npos || what.find("guide.s") != std::string::npos) << what;
  }
  // The check stays silent on the ordinary tolerances.
  for (double tol : {1e-2, 1e-4, 1e-8}) EXPECT_NO_THROW(simulate(m, runOptions(10.0, 0.01, tol, tol))) << tol;
}

TEST(FreeBody, AngularMomentumConservedThroughFlips) {
  const Model m = loadModel(benchmarkModel("free-body"));
  const SimulationResult r = simulate(m, runOptions(20.0, 0.01, 1e-10, 1e-12));
  EXPECT_EQ(r.info.dof(), 6);
  // Intermediate-axis instability: the body z axis (initially along ground z) flips over.
  const auto& roll = channel(r, "q.float.roll");
  const auto& pitch = channel(r, "q.float.pitch");
  double min_cos = 1;
  for (size_t k = 0; k < roll.size(); ++k) min_cos = std::min(min_cos, std::cos(roll[k]) * std::cos(pitch[k]));
  EXPECT_LT(min_cos, -0.9) << "no flip happened";
  // Angular momentum about the origin and linear momentum are invariants.
  for (const char* c : {"x", "y", "z"}) {
    EXPECT_LT(maxDeviation(channel(r, std::string("momentum.angular.") + c)), 1e-6) << c;
    EXPECT_LT(maxDeviation(channel(r, std::string("momentum.linear.") + c)), 1e-8) << c;
  }
  EXPECT_LT(maxDeviation(channel(r, "energy.total")), 1e-6);
}

TEST(SpringMass, StaticDeflectionIsMgOverK) {
  for (double k : {1000.0, 2500.0}) {
    const Model m = loadModel(benchmarkModel("spring-mass"), {{"k", k}, {"c", 2 * 0.2 * std::sqrt(k * 10.0)}});
    const SimulationResult r = simulate(m, runOptions(30.0, 0.01, 1e-9, 1e-11));
    EXPECT_NEAR(channel(r, "q.guide.s").back(), -10.0 * 9.81 / k, 1e-7) << "k = " << k;
    // Natural period 2π sqrt(m/k) (damped: ω_d = ω_n sqrt(1 - ζ²), ζ = 0.2).
    const auto& t = channel(r, "t");
    const auto& v = channel(r, "qd.guide.s");
    const auto zc = zeroCrossings(t, v);
    ASSERT_GE(zc.size(), 4u);
    const double Td = 2.0 * (zc[3] - zc[1]) / 2.0;
    EXPECT_NEAR(Td, 2 * M_PI / (std::sqrt(k / 10.0) * std::sqrt(1 - 0.04)), 1e-4);
  }
}

}  // namespace
}  // namespace camber
