// The bundled coach (models/coach/coach.json) through its maneuvers: mobility, static design,
// straight running, symmetry over the bumps, understeer in the step steer, contact, decay.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "engine/core/errors.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/linearization.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string coachPath() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }
std::string maneuverPath(const std::string& stem) {
  return std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/" + stem + ".json";
}

const Model& coach() {
  static const Model m = loadModel(coachPath());
  return m;
}

// One run per maneuver, shared by the tests that read it.
const SimulationResult& run(const std::string& stem) {
  static std::map<std::string, SimulationResult> cache;
  auto it = cache.find(stem);
  if (it == cache.end()) {
    const Maneuver man = loadManeuver(maneuverPath(stem));
    it = cache.emplace(stem, simulate(applyManeuver(coach(), man), maneuverOptions(man))).first;
  }
  return it->second;
}

double meanOver(const SimulationResult& r, const std::string& ch, double t0, double t1) {
  const auto& t = test::channel(r, "t");
  const auto& v = test::channel(r, ch);
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      s += v[i];
      ++n;
    }
  return s / n;
}

double maxAbsOver(const SimulationResult& r, const std::string& ch, double t0, double t1) {
  const auto& t = test::channel(r, "t");
  const auto& v = test::channel(r, ch);
  double m = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) m = std::max(m, std::abs(v[i]));
  return m;
}

// Steady straight running of the coach (as every maneuver starts).
Data<double> steadyRunning(const Model& m, double speed) {
  Data<double> d(m);
  assemble(d);
  EquilibriumOptions eo;
  eo.speed = speed;
  solveEquilibrium(d, eo);
  return d;
}

std::vector<std::string> tireNames() {
  std::vector<std::string> n;
  for (const ForceElement& e : coach().forces)
    if (e.kind == ForceElement::Kind::Tire) n.push_back(e.name);
  return n;
}

// docs/coach.md lists these 15 independent coordinates (and the 21 closure equations).
TEST(Coach, HasTheDocumentedDegreesOfFreedom) {
  Data<double> d(coach());
  const PartitionInfo info = assemble(d);
  EXPECT_EQ(info.dof(), 15);
  EXPECT_EQ(info.redundant(), 0);
  EXPECT_EQ(coach().bodies.size(), 21u);
  EXPECT_EQ(tireNames().size(), 6u);
  // The 19 design parameters of the paper's Table 1 are named parameters.
  for (const char* p : {"k_f", "l0_f", "c1_f", "c2_f", "c3_f", "c4_f", "v11_f", "v22_f", "k_r", "l0_r", "c1_r", "c2_r",
                        "c3_r", "c4_r", "v11_r", "v22_r", "k_stab_f", "k_stab_r", "k_torsion"})
    EXPECT_GE(coach().findParameter(p), 0) << p;
}

// Static equilibrium at speed: the tire loads carry the weight, the axle split is the chosen
// 6.3 t / 10.7 t within 2 %, and the air springs sit at their loaded (reference) lengths.
TEST(Coach, EquilibriumAxleLoadsAndSpringLengths) {
  const Model m = applyManeuver(coach(), loadManeuver(maneuverPath("step-steer")));
  Data<double> d = steadyRunning(m, loadManeuver(maneuverPath("step-steer")).speed);
  double front = 0, rear = 0, mass = 0;
  for (const Body& b : m.bodies) mass += b.mass.value;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    if (m.forces[k].kind != ForceElement::Kind::Tire) continue;
    EXPECT_TRUE(d.tires[k].contact);
    (d.c[static_cast<size_t>(m.forces[k].body_a)](0) > -3.0 ? front : rear) += d.tires[k].fz;
  }
  EXPECT_NEAR(mass, 17048.0, 1e-6);
  EXPECT_NEAR(front + rear, mass * 9.81, 1e-6 * mass * 9.81);
  const double share = front / (front + rear);
  EXPECT_NEAR(share, 6.3 / 17.0, 0.02 * 6.3 / 17.0);
  Data<double> ref(m);
  positionKinematics(ref);
  int springs = 0;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::PointSpringDamper || e.stiffness.value == 0.0) continue;
    ++springs;
    EXPECT_NEAR(elementState(d, k).length, elementState(ref, k).length, 2e-3) << e.name;
    EXPECT_LT(elementState(d, k).force, 0.0) << e.name << " (air springs are in compression)";
  }
  EXPECT_EQ(springs, 6);
}

// Ride modes of the linearized coach in steady running: body modes 1.0-1.8 Hz, wheel hop
// 8-14 Hz (coach-data.md sanity targets), all modes damped.
TEST(Coach, RideAndWheelHopFrequencies) {
  const Model m = applyManeuver(coach(), loadManeuver(maneuverPath("speed-bumps")));
  Data<double> d = steadyRunning(m, loadManeuver(maneuverPath("speed-bumps")).speed);
  const std::vector<LinearMode> modes = linearModes(d, SolverOptions{});
  bool body_bounce = false, hop = false;
  for (const LinearMode& md : modes) {
    if (md.frequency_hz < 0.05) continue;  // drift of the free lateral position and heading
    EXPECT_GT(md.damping_ratio, 0.0) << md.frequency_hz << " Hz";
    if ((md.body == "body_front" || md.body == "body_rear") && md.motion == "z") {
      body_bounce = true;
      EXPECT_GE(md.frequency_hz, 1.0);
      EXPECT_LE(md.frequency_hz, 1.8);
    }
    if ((md.body == "rear_axle" || md.body.rfind("wheel", 0) == 0) && md.motion == "z") {
      hop = true;
      EXPECT_GE(md.frequency_hz, 8.0);
      EXPECT_LE(md.frequency_hz, 14.0);
    }
  }
  EXPECT_TRUE(body_bounce);
  EXPECT_TRUE(hop);
}

// Steady straight running at constant speed stays straight and level: no lateral drift, no
// heading, roll or pitch change, speed held. The coach is symmetric except for its steering box
// (pitman arm, 5 kg at y = 0.64 m, and the drag link to the relay lever), as in the real
// vehicle; the bounds allow for that and nothing more (over 66 m: 1 mm of lateral drift,
// 0.006 deg of heading).
TEST(Coach, StraightRunningStaysStraightAndLevel) {
  Maneuver man = loadManeuver(maneuverPath("step-steer"));
  man.kind = Maneuver::Kind::Straight;
  man.t_end = 3.0;
  const SimulationResult r = simulate(applyManeuver(coach(), man), maneuverOptions(man));
  EXPECT_LT(test::maxDeviation(test::channel(r, "q.chassis.y")), 1e-3);
  EXPECT_LT(test::maxDeviation(test::channel(r, "vehicle.yaw")), 1e-4);
  EXPECT_LT(test::maxDeviation(test::channel(r, "vehicle.roll")), 1e-6);
  EXPECT_LT(test::maxDeviation(test::channel(r, "vehicle.pitch")), 1e-6);
  EXPECT_LT(test::maxDeviation(test::channel(r, "q.chassis.z")), 1e-5);
  EXPECT_LT(maxAbsOver(r, "vehicle.speed", 0, 3) - man.speed, 1e-4);
  EXPECT_GT(test::channel(r, "q.chassis.x").back(), 0.99 * man.speed * 3.0);
}

// Both bumps of a pair at the same x: the coach stays symmetric (no roll, no lateral motion,
// equal left/right loads) while it pitches and bounces. Bounds: the asymmetric response (from
// the steering box only, see above) stays below 0.2 % of the symmetric one.
TEST(Coach, LeftRightSymmetryOverTheBumps) {
  const SimulationResult& r = run("speed-bumps");
  const double az = maxAbsOver(r, "vehicle.az", 0, 9);
  const double pitch = test::maxDeviation(test::channel(r, "vehicle.pitch"));
  EXPECT_GT(az, 0.3 * 9.81);
  EXPECT_LT(test::maxDeviation(test::channel(r, "vehicle.roll")), 2e-3 * pitch);
  EXPECT_LT(maxAbsOver(r, "vehicle.ay", 0, 9), 2e-3 * az);
  EXPECT_LT(maxAbsOver(r, "vehicle.yaw_rate", 0, 9), 1e-4);
  for (const auto& [l, rr] : std::vector<std::pair<std::string, std::string>>{
           {"fl", "fr"}, {"rl_inner", "rr_inner"}, {"rl_outer", "rr_outer"}}) {
    const auto& a = test::channel(r, "tire." + l + ".fz");
    const auto& b = test::channel(r, "tire." + rr + ".fz");
    double worst = 0, swing = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, std::abs(a[i] - b[i]));
      swing = std::max(swing, std::abs(a[i] - a.front()));
    }
    EXPECT_LT(worst, 2e-3 * swing) << l << " / " << rr;
  }
}

// ISO 7401 step steer: steady state reached (lateral acceleration and yaw rate constant over the
// last second), about 4 m/s², and understeer: the mean front road-wheel steer angle exceeds the
// kinematic (Ackermann) angle L / R = L r / V.
TEST(Coach, StepSteerSteadyStateUndersteers) {
  const SimulationResult& r = run("step-steer");
  const double ay = meanOver(r, "vehicle.ay", 5.0, 6.0);
  EXPECT_GT(ay, 3.5);
  EXPECT_LT(ay, 4.5);
  EXPECT_LT(maxAbsOver(r, "vehicle.ay", 5.0, 6.0) - std::abs(ay), 0.01 * std::abs(ay));
  const double yr = meanOver(r, "vehicle.yaw_rate", 5.0, 6.0);
  const double v = meanOver(r, "vehicle.speed", 5.0, 6.0);
  EXPECT_NEAR(ay, yr * v, 0.02 * ay);  // steady circle: a_y = V r
  const double steer = 0.5 * (meanOver(r, "steer.fl", 5.0, 6.0) + meanOver(r, "steer.fr", 5.0, 6.0));
  const double wheelbase = 6.10;
  const double ackermann = wheelbase * yr / v;
  EXPECT_GT(steer, ackermann * 1.05) << "understeer gradient "
                                     << (steer - ackermann) / (ay / 9.81) * 57.29578 << " deg/g";
  // Roll gradient within 3-8 deg/g (sanity target).
  const double roll = meanOver(r, "vehicle.roll", 5.0, 6.0) * 57.29578;
  EXPECT_GT(roll / (ay / 9.81), 3.0);
  EXPECT_LT(roll / (ay / 9.81), 8.0);
}

// No tire leaves the ground in either maneuver (no lift-off events, every load positive).
TEST(Coach, NoTireLiftsOffInEitherManeuver) {
  for (const char* stem : {"step-steer", "speed-bumps"}) {
    const SimulationResult& r = run(stem);
    for (const std::string& ev : r.events) ADD_FAILURE() << stem << ": " << ev;
    for (const std::string& t : tireNames()) {
      const auto& fz = test::channel(r, "tire." + t + ".fz");
      EXPECT_GT(*std::min_element(fz.begin(), fz.end()), 1000.0) << stem << " tire " << t;
    }
  }
}

// With the input removed the motion decays: one bump pair, then 7 s of flat road; the bodywork
// vertical acceleration dies out (body modes near 1-1.6 Hz with damping ratios of about 0.1).
TEST(Coach, MotionDecaysAfterABump) {
  Maneuver man = loadManeuver(maneuverPath("speed-bumps"));
  man.road.bumps.resize(1);
  man.t_end = 8.0;
  const SimulationResult r = simulate(applyManeuver(coach(), man), maneuverOptions(man));
  const double peak = maxAbsOver(r, "vehicle.az", 0.0, 2.0);
  const double mid = maxAbsOver(r, "vehicle.az", 4.0, 5.0);
  const double late = maxAbsOver(r, "vehicle.az", 7.0, 8.0);
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(mid, 0.2 * peak);
  EXPECT_LT(late, 0.3 * mid);
  EXPECT_LT(late, 0.03 * peak);
}

// An equilibrium that cannot be found is reported, not hidden: air springs whose relaxed length
// (2 cm) cannot carry the coach.
TEST(Coach, EquilibriumFailureIsReported) {
  const Maneuver man = loadManeuver(maneuverPath("step-steer"));
  const Model m = applyManeuver(loadModel(coachPath(), {{"l0_f", 0.02}, {"l0_r", 0.02}}), man);
  try {
    simulate(m, maneuverOptions(man));
    ADD_FAILURE() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("equilibrium"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace camber
