// ISO 7401 step-steer metrics (engine/maneuvers/iso7401): against the closed forms of a
// second-order response over damping ratios and sample intervals; the steering-wheel input of
// the coach (steering_ratio) against the actuator input; its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/maneuvers/iso7401.hpp"
#include "engine/optimization/objectives.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

// Unit step response of ω²/(s² + 2ζω s + ω²) at τ ≥ 0.
double secondOrder(double zeta, double w, double tau) {
  if (tau <= 0) return 0;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * w * tau) * (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau));
}

// The first τ where the response reaches `level` (bisection on its rising part).
double riseTime(double zeta, double w, double level) {
  double a = 0, b = M_PI / (w * std::sqrt(1 - zeta * zeta));
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    (secondOrder(zeta, w, c) < level ? a : b) = c;
  }
  return 0.5 * (a + b);
}

// A steering step between two samples (its 50 % point halfway), yaw rate and a_y second-order
// responses with their own gains, damping and frequencies, roll proportional to a_y: every metric
// against its closed form (peak time π/ω_d, overshoot exp(-πζ/√(1-ζ²)), 90 % times by bisection).
TEST(Iso7401, SecondOrderResponses) {
  for (double h : {0.01, 0.001})
    for (double zeta : {0.3, 0.5, 0.7}) {
      const double wr = 2 * M_PI * 1.1, wa = 2 * M_PI * 0.8, za = 0.8, delta = 1.5, t_step = 1.0;
      const double t_ref = t_step - 0.5 * h;
      std::vector<double> t, steer, r, ay, roll;
      for (int k = 0; k * h <= 12.0 + 1e-12; ++k) {
        const double tk = k * h;
        t.push_back(tk);
        steer.push_back(tk >= t_step - 1e-12 ? delta : 0.0);
        r.push_back(0.25 * delta * secondOrder(zeta, wr, tk - t_ref));
        ay.push_back(3.0 * delta * secondOrder(za, wa, tk - t_ref));
        roll.push_back(0.011 * ay.back());
      }
      const StepSteerMetrics m = stepSteerMetrics(t, steer, r, ay, roll);
      const double wd = wr * std::sqrt(1 - zeta * zeta);
      EXPECT_NEAR(m.t_ref, t_ref, 1e-12);
      EXPECT_NEAR(m.steer_final, delta, 1e-12);
      EXPECT_NEAR(m.yaw_rate_gain, 0.25, 1e-6);
      EXPECT_NEAR(m.ay_gain, 3.0, 1e-4);
      EXPECT_NEAR(m.roll_gradient, 0.011, 1e-9);
      EXPECT_NEAR(m.yaw_peak_time, M_PI / wd, 0.05 * h) << "zeta " << zeta << " h " << h;
      EXPECT_NEAR(m.yaw_overshoot, std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 2 * h * h + 1e-5) << zeta;
      // Linear interpolation of the crossing: error below h² × the curvature.
      EXPECT_NEAR(m.yaw_response_time, riseTime(zeta, wr, 0.9), 0.5 * h * h * wr * wr + 1e-6) << zeta;
      EXPECT_NEAR(m.ay_response_time, riseTime(za, wa, 0.9), 0.5 * h * h * wa * wa + 1e-6);
    }
}

TEST(Iso7401, BadRecordsAreRefused) {
  const std::vector<double> t = {0, 1, 2, 3, 4}, zero(5, 0.0), one = {0, 1, 1, 1, 1};
  EXPECT_THROW(stepSteerMetrics(t, zero, one, one, one), std::invalid_argument);   // no input
  EXPECT_THROW(stepSteerMetrics(t, one, zero, one, one), std::invalid_argument);   // no yaw response
  EXPECT_THROW(stepSteerMetrics({0, 1}, {0, 1}, {0, 1}, {0, 1}, {0, 1}), std::invalid_argument);
}

std::string path(const std::string& rel) { return std::string(CAMBER_SOURCE_DIR) + "/" + rel; }

// The steering-wheel maneuver drives the coach exactly as the actuator one (ratio 18), and its
// metrics are per steering-wheel angle: the actuator-angle gains divided by the ratio.
TEST(Iso7401, CoachSteeringWheelInput) {
  const Model coach = loadModel(path("models/coach/coach.json"));
  EXPECT_DOUBLE_EQ(coach.vehicle.steering_ratio, 18.0);
  const Maneuver wheel = loadManeuver(path("models/maneuvers/step-steer-wheel.json"));
  Maneuver actuator = loadManeuver(path("models/maneuvers/step-steer.json"));
  actuator.dt_out = wheel.dt_out;
  actuator.tire_relaxation = wheel.tire_relaxation;  // the ISO maneuver relaxes the tires
  const SimulationResult rw = simulate(applyManeuver(coach, wheel), maneuverOptions(wheel));
  const SimulationResult ra = simulate(applyManeuver(coach, actuator), maneuverOptions(actuator));
  const auto& aw = test::channel(rw, "vehicle.ay");
  const auto& aa = test::channel(ra, "vehicle.ay");
  ASSERT_EQ(aw.size(), aa.size());
  for (size_t k = 0; k < aw.size(); ++k) EXPECT_NEAR(aw[k], aa[k], 1e-9) << k;
  const Model mw = applyManeuver(coach, wheel);
  const Evaluation ev = evaluateRun(mw, wheel, rw, nullptr);
  ASSERT_TRUE(ev.has_iso7401);
  EXPECT_TRUE(ev.steer_is_wheel);
  const StepSteerMetrics& k = ev.iso7401;
  EXPECT_NEAR(k.steer_final, 1.44, 1e-6);
  EXPECT_NEAR(k.t_ref, 1.1, 1e-3);  // the quintic ramp's midpoint: t0 + 0.5 × 1.44 / 7.2
  // Steady state: a_y × yaw rate relation of a steady turn, a_y ≈ V r (sideslip rate zero).
  EXPECT_NEAR(k.ay_ss, 22.2 * k.yaw_rate_ss, 0.02 * k.ay_ss);
  EXPECT_GT(k.yaw_response_time, 0.05);
  EXPECT_LT(k.yaw_response_time, 2.0);  // 1.09 s measured: a 17 t coach
  // coach-data.md: a roll gradient of 3-8 deg/g (6.2 measured).
  EXPECT_GT(k.roll_gradient * 180 / M_PI * 9.81, 3.0);
  EXPECT_LT(k.roll_gradient * 180 / M_PI * 9.81, 8.0);
  EXPECT_GT(k.ay_response_time, k.yaw_response_time);  // a_y lags the yaw rate (sideslip builds up)
  EXPECT_GT(k.roll_gradient, 0.0);
  // A vehicle without a ratio cannot take a steering-wheel maneuver.
  Model no_ratio = coach;
  no_ratio.vehicle.steering_ratio = 0;
  EXPECT_THROW(applyManeuver(no_ratio, wheel), InputError);
  nlohmann::json doc = JsonIn::parseFile(path("models/maneuvers/step-steer-wheel.json"));
  doc["steering"]["amplitude"] = 0.08;
  EXPECT_THROW(parseManeuver(doc, "m.json", ""), InputError);
}

}  // namespace
}  // namespace camber
