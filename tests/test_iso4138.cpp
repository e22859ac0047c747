// ISO 4138 steady-state circular driving (engine/maneuvers/iso4138): the slopes and their
// derivatives against closed forms and differences, the gradients of a linear bicycle model's own
// response, then the coach: its low-a_y understeer gradient against the linear bicycle model of
// the same vehicle, and the understeer objective's gradient against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/maneuvers/iso4138.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string path(const std::string& rel) { return std::string(CAMBER_SOURCE_DIR) + "/" + rel; }

TEST(Iso4138, SlopeAndItsDerivative) {
  std::vector<double> x, y, dx, dy;
  for (int k = 0; k < 40; ++k) {
    x.push_back(0.1 * k + 0.01 * std::sin(k));
    y.push_back(2.0 + 0.3 * x.back() + 0.05 * std::cos(3 * k));
    dx.push_back(0.2 * std::cos(k));
    dy.push_back(0.7 * std::sin(2 * k) + 0.1 * k);
  }
  std::vector<size_t> idx;
  for (size_t k = 3; k < 35; ++k) idx.push_back(k);
  // An exact line: slope recovered.
  std::vector<double> line;
  for (double v : x) line.push_back(1.5 - 0.25 * v);
  EXPECT_NEAR(slope(x, line, idx), -0.25, 1e-14);
  // The derivative against central differences of the slope along (dx, dy).
  for (double h : {1e-4, 1e-5}) {
    std::vector<double> xp = x, yp = y, xm = x, ym = y;
    for (size_t k = 0; k < x.size(); ++k) {
      xp[k] += h * dx[k];
      yp[k] += h * dy[k];
      xm[k] -= h * dx[k];
      ym[k] -= h * dy[k];
    }
    const double fd = (slope(xp, yp, idx) - slope(xm, ym, idx)) / (2 * h);
    EXPECT_NEAR(slopeDerivative(x, y, dx, dy, idx), fd, 1e-6 * std::abs(fd) + 1e-9) << "h " << h;
  }
}

// The steady states of a linear bicycle model at speed V: δ_f = L/R + K a_y, 1/R = a_y / V², r = a_y / V,
// with a lag (the input leads the response by a constant time), roll and sideslip linear in a_y:
// every gradient is recovered, over speeds, gradients (under- and oversteer) and window choices.
TEST(Iso4138, LinearBicycleGradients) {
  for (double V : {15.0, 25.0})
    for (double K : {0.004, -0.001, 0.0})
      for (double ratio : {18.0, 24.5}) {
        const double L = 6.1, lag = 0.3, rate = 0.002;  // road-wheel rad/s
        SteadyStateChannels c;
        for (int k = 0; k <= 400; ++k) {
          const double t = 0.1 * k;
          const double df = rate * std::max(0.0, t - 1.0);   // road-wheel angle, linear ramp
          const double dl = rate * std::max(0.0, t - 1.0 - lag);  // the response follows `lag` later
          const double ay = dl / (L / (V * V) + K);
          c.t.push_back(t);
          c.ay.push_back(ay);
          c.speed.push_back(V);
          c.yaw_rate.push_back(ay / V);
          c.steer_front.push_back(df);
          c.steer_rear.push_back(0.0);
          c.steer_wheel.push_back(ratio * df);
          c.roll.push_back(0.011 * ay);
          c.sideslip.push_back(-0.002 * ay);
        }
        const SteadyStateMetrics m = steadyStateMetrics(c, L, 0.3, 1.5);
        EXPECT_NEAR(m.understeer_gradient, K, 1e-10) << "V " << V << " K " << K;
        EXPECT_NEAR(m.understeer_gradient_sw, K, 1e-10);
        EXPECT_NEAR(m.overall_ratio, ratio, 1e-12);
        EXPECT_NEAR(m.steer_gradient, ratio * (L / (V * V) + K), 1e-9);
        EXPECT_NEAR(m.roll_gradient, 0.011, 1e-12);
        EXPECT_NEAR(m.sideslip_gradient, -0.002, 1e-12);
        EXPECT_GT(m.samples, 5u);
      }
}

TEST(Iso4138, WindowOutsideTheRunIsAnError) {
  SteadyStateChannels c;
  for (int k = 0; k < 50; ++k) {
    c.t.push_back(k);
    c.ay.push_back(0.01 * k);
    c.speed.push_back(20);
    c.yaw_rate.push_back(0.0005 * k);
    c.steer_front.push_back(0.001 * k);
    c.steer_rear.push_back(0);
    c.steer_wheel.push_back(0.02 * k);
    c.roll.push_back(0);
    c.sideslip.push_back(0);
  }
  EXPECT_THROW(steadyStateWindow(c, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(steadyStateWindow(c, 0.2, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(steadyStateWindow(c, 0.1, 0.3));
}

Maneuver coachSteadyState(double rtol) {
  Maneuver man = loadManeuver(path("models/maneuvers/steady-state-circular.json"));
  man.integrator.rtol = rtol;
  man.integrator.atol = 0.1 * rtol;
  return man;
}

// The coach: the understeer gradient from the road wheels at low a_y (0.3-1.0 m/s²) against the
// linear bicycle model of the same vehicle (axle loads, the tires' cornering and aligning
// stiffnesses at the static state). The coach is nearly neutral by its tires (W/C is 0.0177 front
// and 0.0173 rad/(m/s²) rear), so K is a small difference of two large numbers: the aligning
// moments move it from 0.18 to 0.45 deg/g, and what the bicycle model leaves out (the rear twin
// tires' scrub and the rolling resistance's left-right difference, a yaw moment of -250 N m per
// m/s² against the turn; camber thrust) adds 0.29 deg/g, 1.6 % of an axle's slip-angle gradient
// (docs/maneuvers.md). At three tolerances; the window's upper end at 1 and 2 m/s² (load transfer
// raises K with a_y).
TEST(Iso4138, CoachUndersteerGradientAgreesWithTheBicycleModel) {
  const Model coach = loadModel(path("models/coach/coach.json"));
  const double deg_g = 180.0 / M_PI * 9.81;
  for (double rtol : {1e-4, 1e-5, 1e-6}) {
    const Maneuver man = coachSteadyState(rtol);
    const Model m = applyManeuver(coach, man);
    const SimulationResult r = simulate(m, maneuverOptions(man));
    double K_low = 0;
    for (double ay_max : {1.0, 2.0}) {
      Maneuver w = man;
      w.ay_min = 0.3;
      w.ay_max = ay_max;
      const Evaluation ev = evaluateRun(m, w, r, nullptr);
      ASSERT_TRUE(ev.has_iso4138);
      const Evaluation::Bicycle& b = ev.bicycle;
      const double K = ev.iso4138.understeer_gradient * deg_g;
      const double Kb = b.understeer_gradient * deg_g, Ka = b.understeer_gradient_aligning * deg_g;
      EXPECT_EQ(b.front_tires.size(), 2u);
      EXPECT_EQ(b.rear_tires.size(), 4u);
      EXPECT_NEAR(ev.iso4138.wheelbase, 6.1, 0.2);
      EXPECT_NEAR(b.front_load + b.rear_load, 17048 * 9.81, 0.01 * 17048 * 9.81);
      // Each effect the bicycle model adds or leaves out makes the coach understeer more.
      EXPECT_GT(Kb, 0.0) << "the coach understeers";
      EXPECT_GT(Ka, Kb);
      EXPECT_GT(K, Ka);
      if (ay_max == 1.0) {
        K_low = K;
        EXPECT_NEAR(K, Ka, 0.35) << "rtol " << rtol << ": K " << K << " deg/g, bicycle with aligning moments " << Ka
                                 << ", without " << Kb;
      } else {
        EXPECT_GT(K, K_low) << "load transfer raises the understeer gradient with a_y";
      }
      // The coach rolls outwards, about its ISO 7401 value (6.2 deg/g at 0.4 g).
      const double roll_deg_g = ev.iso4138.roll_gradient * deg_g;
      EXPECT_GT(roll_deg_g, 3.0);
      EXPECT_LT(roll_deg_g, 8.0);
      // The overall ratio: the box (18) times the linkage's 1.36 (docs/coach.md).
      EXPECT_NEAR(ev.iso4138.overall_ratio, 24.5, 1.0);
    }
  }
}

// The understeer objective's exact gradient against central differences of whole runs (rtol 1e-11,
// relative step 1e-3). Measured: k_stab_f AD 7.92874e-10, FD 7.92874e-10 (4e-7 apart); l0_r AD
// -9.67471e-3, FD -9.67306e-3 (1.7e-4: the window's sample set is the nominal run's, while the
// differenced runs each take their own).
TEST(Iso4138, CoachUndersteerObjectiveGradientMatchesFiniteDifferences) {
  const Maneuver man = coachSteadyState(1e-9);
  const Maneuver fd = coachSteadyState(1e-11);
  const Model m = applyManeuver(loadModel(path("models/coach/coach.json")), man);
  for (const char* name : {"k_stab_f", "l0_r"}) {
    const std::vector<int> sel = selectParameters(m, {name});
    const Evaluation ev = evaluateManeuver(m, man, sel);
    const double b = m.parameters[static_cast<size_t>(sel[0])].value, h = 1e-3 * b;
    const Model mp = applyManeuver(loadModel(path("models/coach/coach.json"), {{name, b + h}}), fd);
    const Model mm = applyManeuver(loadModel(path("models/coach/coach.json"), {{name, b - h}}), fd);
    const double fp = evaluateManeuver(mp, fd, {}).objective.value, fm = evaluateManeuver(mm, fd, {}).objective.value;
    const double g = (fp - fm) / (2 * h);
    EXPECT_NE(ev.objective.gradient[0], 0.0);
    EXPECT_NEAR(ev.objective.gradient[0], g, 1e-3 * std::abs(g)) << name << ": AD " << ev.objective.gradient[0] << " FD " << g;
  }
}

}  // namespace
}  // namespace camber
