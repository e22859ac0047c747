// Vehicle path of the engine on the rigid four-wheel test vehicle: tires on the road, the PI
// speed controller, steady straight running solved by the equilibrium solver, bumps.
#include <gtest/gtest.h>

#include <numeric>

#include "engine/integration/equilibrium.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string examplePath(const std::string& stem) {
  return std::string(CAMBER_SOURCE_DIR) + "/models/examples/" + stem + ".json";
}

double totalMass(const Model& m) {
  double s = 0;
  for (const Body& b : m.bodies) s += b.mass.value;
  return s;
}

TEST(Equilibrium, TireLoadsCarryTheWeightAndRatesRoll) {
  const Model m = loadModel(examplePath("rigid-vehicle"), {{"v_target", 15.0}});
  Data<double> d(m);
  assemble(d);
  EquilibriumOptions o;
  o.speed = 15.0;
  const EquilibriumReport rep = solveEquilibrium(d, o);
  EXPECT_LE(rep.residual, 1e-8);
  double fz = 0, fx = 0;
  for (size_t e = 0; e < m.forces.size(); ++e)
    if (m.forces[e].kind == ForceElement::Kind::Tire) {
      EXPECT_TRUE(d.tires[e].contact);
      fz += d.tires[e].fz;
      fx += d.tires[e].fx;
    }
  // Vertical balance: Σ Fz = m g; longitudinal: drive force balances rolling resistance.
  EXPECT_NEAR(fz, totalMass(m) * 9.81, 1e-6 * fz);
  EXPECT_NEAR(fx, 0.0, 1e-6 * fz);
  // Wheel spin rates near v / Re (small driving slip on the rear).
  const int spin = m.vehicle.spin.front();
  EXPECT_NEAR(d.zd(spin) * 0.526, 15.0, 0.2);
  // Symmetric vehicle: no lateral force, no roll.
  EXPECT_NEAR(d.zdd(m.vehicle.cyclic[1]), 0.0, 1e-6);
}

TEST(Equilibrium, StraightRunStaysSteady) {
  const Model base = loadModel(examplePath("rigid-vehicle"));
  Maneuver man;
  man.kind = Maneuver::Kind::Straight;
  man.speed = 12.0;
  man.t_end = 3.0;
  man.dt_out = 0.05;
  const SimulationResult r = simulate(applyManeuver(base, man), maneuverOptions(man));
  for (const char* ch : {"vehicle.speed"}) {
    const auto& v = test::channel(r, ch);
    for (double x : v) EXPECT_NEAR(x, 12.0, 1e-4) << ch;
  }
  for (const char* ch : {"vehicle.ax", "vehicle.ay", "vehicle.az", "vehicle.yaw_rate"})
    for (double x : test::channel(r, ch)) EXPECT_NEAR(x, 0.0, 1e-4) << ch;
  // It started in equilibrium, so it did not need to settle: few steps.
  EXPECT_LT(r.stats.steps, 200);
}

TEST(Equilibrium, SpeedControllerRejectsAHeadwind) {
  // From steady running at 10 m/s, a 4 kN resisting force ramps in at t = 1 s: the PI controller
  // must bring the speed back to its target (integral action: no steady error).
  const Model base = loadModel(examplePath("rigid-vehicle"));
  Maneuver man;
  man.speed = 10.0;
  man.t_end = 30.0;
  man.dt_out = 0.1;
  Model m = applyManeuver(base, man);
  ForceElement wind;
  wind.kind = ForceElement::Kind::AppliedForce;
  wind.name = "headwind";
  wind.body_a = m.findBody("chassis");
  wind.pa = Eigen::Vector3d(-1.5, 0, 0.9);
  wind.fx.kind = TimeFunction::Kind::Ramp;
  wind.fx.a = Real{0, -1};
  wind.fx.b = Real{-4000, -1};
  wind.fx.t0 = Real{1.0, -1};
  wind.fx.duration = Real{1.0, -1};
  m.forces.push_back(wind);
  const SimulationResult r = simulate(m, maneuverOptions(man));
  const auto& v = test::channel(r, "vehicle.speed");
  const double vmin = *std::min_element(v.begin(), v.end());
  EXPECT_LT(vmin, 9.99) << "the headwind must slow the vehicle first";
  EXPECT_NEAR(v.back(), 10.0, 0.01);
}

TEST(Equilibrium, SpeedGuessDoesNotMatter) {
  // The controller's target decides the speed; the option is only Newton's starting point.
  const Model base = loadModel(examplePath("rigid-vehicle"), {{"v_target", 12.0}});
  Data<double> d(base);
  assemble(d);
  EquilibriumOptions eo;
  eo.speed = 10.0;
  solveEquilibrium(d, eo);
  EXPECT_NEAR(d.zd(base.vehicle.cyclic[0]), 12.0, 1e-3);
}

TEST(Bumps, SymmetricVehicleStaysSymmetricOverBumps) {
  const Model base = loadModel(examplePath("rigid-vehicle"));
  Maneuver man;
  man.kind = Maneuver::Kind::SpeedBumps;
  man.speed = 5.0;
  man.t_end = 3.0;
  man.dt_out = 0.01;
  man.integrator.max_step = 0.005;
  man.road.bumps = {SpeedBump{3.0, 0.5, 0.03}, SpeedBump{8.0, 0.5, 0.03}};
  const SimulationResult r = simulate(applyManeuver(base, man), maneuverOptions(man));
  const auto& fl = test::channel(r, "tire.fl.fz");
  const auto& fr = test::channel(r, "tire.fr.fz");
  double peak = 0, asym = 0;
  for (size_t k = 0; k < fl.size(); ++k) {
    peak = std::max(peak, fl[k]);
    asym = std::max(asym, std::abs(fl[k] - fr[k]));
  }
  EXPECT_GT(peak, 1.2 * fl.front()) << "the bump must load the front tires";
  EXPECT_LT(asym, 1e-3 * peak) << "left and right hit the bump at once";
  for (double x : test::channel(r, "vehicle.roll")) EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_GT(*std::max_element(test::channel(r, "vehicle.az").begin(), test::channel(r, "vehicle.az").end()), 0.5);
}

}  // namespace
}  // namespace camber
