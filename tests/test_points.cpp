// Measuring points and whole-vehicle channels (engine/integration/vehicle_channels.hpp) on the
// bundled coach: each channel against a second way of computing it (centres of mass of the
// bodies, time derivatives of the positions, the momentum, the torsion joint, gravity at rest).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/maneuvers/maneuver.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string coachPath() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }

const Model& coach() {
  static const Model m = loadModel(coachPath());
  return m;
}

// The step steer's first 2.5 s (the transient and the start of the steady turn) at rtol 1e-9,
// sampled every 2 ms, so that central differences of the channels are accurate.
struct CoachRun {
  Model model;
  SimulationResult result;
};
const CoachRun& stepSteer() {
  static const CoachRun r = [] {
    Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json");
    CoachRun out{applyManeuver(coach(), man), {}};
    SimulationOptions o = maneuverOptions(man);
    o.t_end = 2.5;
    o.dt_out = 0.002;
    o.integrator.rtol = 1e-9;
    o.integrator.atol = 1e-11;
    out.result = simulate(out.model, o);
    return out;
  }();
  return r;
}

double movingMass(const Model& m) {
  double s = 0;
  for (const Body& b : m.bodies)
    if (b.node >= 0) s += b.mass.value;
  return s;
}

TEST(Points, CoachHasItsMeasuringPoints) {
  const Model& m = coach();
  std::vector<std::string> names;
  for (const MeasuringPoint& p : m.points) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"cg", "driver_seat", "front_passenger", "rear_passenger"}));
  // "cg": the centre of mass of the model's bodies at the reference configuration, computed.
  const MeasuringPoint& cg = m.points.front();
  ASSERT_TRUE(cg.at_cg);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Body& b : m.bodies) moment += b.mass.value * Eigen::Vector3d(b.com[0].value, b.com[1].value, b.com[2].value);
  EXPECT_LT((cg.position - moment / movingMass(m)).norm(), 1e-12);
  // coach-data.md: the whole-vehicle com 1.4 m high, 6.3 t / 10.7 t axle loads on a 6.1 m
  // wheelbase from the front axle at x = 0: x = -6.1 m × 10.7 / 17.0.
  EXPECT_NEAR(cg.position.z(), 1.40, 0.005);
  EXPECT_NEAR(cg.position.x(), -6.1 * 10.7 / 17.0, 0.05);
  EXPECT_EQ(m.bodies[static_cast<size_t>(cg.body)].name, "body_rear");
}

// vehicle.cg.x|y|z against the mass-weighted mean of every body's pos.<body>.* channel.
TEST(Points, VehicleCgIsTheMassWeightedMeanOfTheBodies) {
  const CoachRun& run = stepSteer();
  const Model& m = run.model;
  const double M = movingMass(m);
  const char* xyz[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const auto& cg = test::channel(run.result, std::string("vehicle.cg.") + xyz[i]);
    std::vector<double> sum(cg.size(), 0.0);
    for (const Body& b : m.bodies) {
      if (b.node < 0) continue;
      const auto& pos = test::channel(run.result, "pos." + b.name + "." + xyz[i]);
      for (size_t k = 0; k < sum.size(); ++k) sum[k] += b.mass.value * pos[k] / M;
    }
    for (size_t k = 0; k < sum.size(); k += 50) EXPECT_NEAR(cg[k], sum[k], 1e-9 * (1 + std::abs(sum[k]))) << xyz[i] << " sample " << k;
  }
}

// Velocity and acceleration channels (intermediate axes: turned by the bodywork's yaw angle, the
// vehicle.yaw channel) against central differences of the ground-axes position and velocity.
// A missing term shows: ω × v alone is 0.17 rad/s × 22 m/s = 3.7 m/s² in the turn.
void checkDerivatives(const std::string& base, const std::string& vel, const std::string& acc) {
  const SimulationResult& r = stepSteer().result;
  const auto& t = test::channel(r, "t");
  const auto& psi = test::channel(r, "vehicle.yaw");
  auto ch = [&](const std::string& n) { return test::channel(r, n); };
  const std::vector<double> x = ch(base + "x"), y = ch(base + "y"), z = ch(base + "z");
  const std::vector<double> vx = ch(vel + "vx"), vy = ch(vel + "vy");
  const std::vector<double> ax = ch(acc + "ax"), ay = ch(acc + "ay"), az = ch(acc + "az");
  const bool has_vz = r.find(vel + "vz") != nullptr;
  const std::vector<double> vz = has_vz ? ch(vel + "vz") : std::vector<double>();
  // Ground-axes velocity from the intermediate-axes channels.
  std::vector<double> gx(t.size()), gy(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    gx[k] = std::cos(psi[k]) * vx[k] - std::sin(psi[k]) * vy[k];
    gy[k] = std::sin(psi[k]) * vx[k] + std::cos(psi[k]) * vy[k];
  }
  double worst_v = 0, worst_a = 0, max_a = 0;
  for (size_t k = 1; k + 1 < t.size(); ++k) {
    const double h2 = t[k + 1] - t[k - 1];
    const double dx = (x[k + 1] - x[k - 1]) / h2, dy = (y[k + 1] - y[k - 1]) / h2, dz = (z[k + 1] - z[k - 1]) / h2;
    worst_v = std::max({worst_v, std::abs(dx - gx[k]), std::abs(dy - gy[k])});
    if (has_vz) worst_v = std::max(worst_v, std::abs(dz - vz[k]));
    const double agx = (gx[k + 1] - gx[k - 1]) / h2, agy = (gy[k + 1] - gy[k - 1]) / h2;
    const double aix = std::cos(psi[k]) * agx + std::sin(psi[k]) * agy;
    const double aiy = -std::sin(psi[k]) * agx + std::cos(psi[k]) * agy;
    worst_a = std::max({worst_a, std::abs(aix - ax[k]), std::abs(aiy - ay[k])});
    if (has_vz) worst_a = std::max(worst_a, std::abs((vz[k + 1] - vz[k - 1]) / h2 - az[k]));
    max_a = std::max({max_a, std::abs(ax[k]), std::abs(ay[k]), std::abs(az[k])});
  }
  // Central differences over 4 ms: truncation h² v⃛ / 6 and the integrator's error (measured:
  // at most 1.7e-5 m/s and 7.4e-4 m/s² over the four points and the CG).
  EXPECT_LT(worst_v, 1e-4) << base << " [m/s]";
  EXPECT_LT(worst_a, 5e-3) << base << " [m/s²]";
  EXPECT_GT(max_a, 1.0) << base << ": the turn's lateral acceleration";
}

TEST(Points, VelocitiesAndAccelerationsAreTheDerivativesOfThePositions) {
  for (const char* p : {"cg", "driver_seat", "front_passenger", "rear_passenger"}) {
    const std::string base = std::string("point.") + p + ".";
    checkDerivatives(base, base, base);
  }
  checkDerivatives("vehicle.cg.", "vehicle.cg.", "vehicle.cg.");
}

// The whole vehicle's acceleration is the rate of its momentum (recorded from the bodies'
// velocities, ground axes) over its mass: Σ m a = d/dt Σ m v.
TEST(Points, VehicleCgAccelerationIsTheRateOfTheMomentum) {
  const CoachRun& run = stepSteer();
  const SimulationResult& r = run.result;
  const double M = movingMass(run.model);
  const auto& t = test::channel(r, "t");
  const auto& psi = test::channel(r, "vehicle.yaw");
  const auto& px = test::channel(r, "momentum.linear.x");
  const auto& py = test::channel(r, "momentum.linear.y");
  const auto& pz = test::channel(r, "momentum.linear.z");
  const auto& ax = test::channel(r, "vehicle.cg.ax");
  const auto& ay = test::channel(r, "vehicle.cg.ay");
  const auto& az = test::channel(r, "vehicle.cg.az");
  double worst = 0;
  for (size_t k = 1; k + 1 < t.size(); ++k) {
    const double h2 = t[k + 1] - t[k - 1];
    const double gx = (px[k + 1] - px[k - 1]) / h2 / M, gy = (py[k + 1] - py[k - 1]) / h2 / M;
    const double gz = (pz[k + 1] - pz[k - 1]) / h2 / M;
    worst = std::max({worst, std::abs(std::cos(psi[k]) * gx + std::sin(psi[k]) * gy - ax[k]),
                      std::abs(-std::sin(psi[k]) * gx + std::cos(psi[k]) * gy - ay[k]), std::abs(gz - az[k])});
  }
  EXPECT_LT(worst, 5e-3);
  // Steady turn at the end of the window: a_y at the CG near the bodywork's (same turn, v²/R).
  EXPECT_NEAR(ay.back(), test::channel(r, "vehicle.ay").back(), 0.1);
  EXPECT_GT(ay.back(), 3.0);
}

// Sprung roll and pitch: the torsion joint turns the rear half about the body's x axis, so its
// roll is the front half's plus the torsion angle and its pitch the same; the sprung roll is the
// mass-weighted mean.
TEST(Points, SprungRollIsTheMassWeightedMeanOfTheTwoHalves) {
  const CoachRun& run = stepSteer();
  const SimulationResult& r = run.result;
  const Model& m = run.model;
  const double mf = m.bodies[static_cast<size_t>(m.findBody("body_front"))].mass.value;
  const double mr = m.bodies[static_cast<size_t>(m.findBody("body_rear"))].mass.value;
  const auto& roll = test::channel(r, "vehicle.roll");
  const auto& pitch = test::channel(r, "vehicle.pitch");
  const auto& torsion = test::channel(r, "q.torsion.angle");
  const auto& sroll = test::channel(r, "vehicle.sprung.roll");
  const auto& spitch = test::channel(r, "vehicle.sprung.pitch");
  double max_torsion = 0;
  for (size_t k = 0; k < roll.size(); ++k) {
    EXPECT_NEAR(sroll[k], roll[k] + mr / (mf + mr) * torsion[k], 1e-12) << k;
    EXPECT_NEAR(spitch[k], pitch[k], 1e-12) << k;
    max_torsion = std::max(max_torsion, std::abs(torsion[k]));
  }
  EXPECT_GT(max_torsion, 1e-4);  // the two halves do differ
}

// At rest in steady straight running (the maneuver's start) an accelerometer reads gravity's
// reaction: |a - g| = 9.81 m/s², along the body's z axis within its small pitch.
TEST(Points, AccelerometerReadsGravityInSteadyRunning) {
  const SimulationResult& r = stepSteer().result;
  const double sx = test::channel(r, "point.cg.sensor.x").front();
  const double sy = test::channel(r, "point.cg.sensor.y").front();
  const double sz = test::channel(r, "point.cg.sensor.z").front();
  EXPECT_NEAR(std::sqrt(sx * sx + sy * sy + sz * sz), 9.81, 1e-4);
  EXPECT_NEAR(sz, 9.81, 1e-3);
  EXPECT_NEAR(test::channel(r, "point.cg.ax").front(), 0.0, 1e-4);
  // Only the points that ask for it have sensor channels.
  EXPECT_EQ(r.find("point.driver_seat.sensor.z"), nullptr);
}

}  // namespace
}  // namespace camber
