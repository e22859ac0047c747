// First-order tire relaxation (transient slip): the PAC2002 relaxation lengths from the property
// file's coefficients; the coach's step steer with and without it: the lateral force builds up
// later by about the relaxation time σ/V, the steady state does not change, and the equilibrium
// start is the same. (The relaxation states' sensitivities against central differences:
// Sensitivity.CoachWithTireRelaxationMatchesFiniteDifferences.)
#include <gtest/gtest.h>

#include <cmath>

#include "engine/maneuvers/maneuver.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/tires/pac2002.hpp"
#include "engine/tires/tir_file.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string path(const std::string& rel) { return std::string(CAMBER_SOURCE_DIR) + "/" + rel; }

// σα = PTY1 sin(2 atan(Fz / (PTY2 Fz0))) (1 - PKY3 |γ|) R0, σκ = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) R0 / Fz0,
// written out from the file's numbers at three loads and two cambers.
TEST(TireRelaxation, LengthsFromThePropertyFile) {
  const TireProperties p = loadTirFile(path("assets/tires/truck_315-80R22.5_pac2002.tir"));
  ASSERT_TRUE(hasRelaxationLengths(p));
  EXPECT_DOUBLE_EQ(p.PTY1, 1.2);
  EXPECT_DOUBLE_EQ(p.PTX1, 1.5);
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN;
  for (double load : {0.5, 1.0, 2.0})
    for (double gamma : {0.0, 0.03}) {
      const double fz = load * Fz0, dfz = load - 1.0;
      const RelaxationLengths<double> s = pac2002RelaxationLengths(p, fz, gamma);
      const double sa = p.PTY1 * std::sin(2 * std::atan(fz / (p.PTY2 * Fz0))) * (1 - p.PKY3 * gamma) * R0;
      const double sk = fz * (p.PTX1 + p.PTX2 * dfz) * std::exp(-p.PTX3 * dfz) * R0 / Fz0;
      EXPECT_NEAR(s.alpha, sa, 1e-12) << load << " " << gamma;
      EXPECT_NEAR(s.kappa, sk, 1e-12) << load << " " << gamma;
    }
  // At the nominal load: 1.2 sin(2 atan 0.4) 0.548 m = 0.45 m and 1.5 × 0.548 m = 0.82 m.
  EXPECT_NEAR(pac2002RelaxationLengths(p, Fz0, 0.0).alpha, 0.4535, 1e-3);
  EXPECT_NEAR(pac2002RelaxationLengths(p, Fz0, 0.0).kappa, 0.822, 1e-3);
}

// The first time the channel reaches `level` (linear between samples), after t0.
double crossing(const SimulationResult& r, const std::string& ch, double level, double t0) {
  const auto& t = test::channel(r, "t");
  const auto& v = test::channel(r, ch);
  for (size_t k = 1; k < t.size(); ++k)
    if (t[k] > t0 && (v[k - 1] - level) * (v[k] - level) <= 0 && v[k] != v[k - 1])
      return t[k - 1] + (level - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]);
  return NAN;
}

// The ISO 7401 step steer (steering-wheel input, relaxation on by default) against the same with
// the tires' relaxation off, at three tolerances.
TEST(TireRelaxation, StepSteerOnsetIsDelayedAndTheSteadyStateUnchanged) {
  const Model coach = loadModel(path("models/coach/coach.json"));
  const Maneuver base = loadManeuver(path("models/maneuvers/step-steer-wheel.json"));
  ASSERT_EQ(base.tire_relaxation, 1) << "ISO transient maneuvers relax the tires by default";
  for (double rtol : {1e-4, 1e-5, 1e-6}) {
    Maneuver on = base, off = base;
    on.integrator.rtol = off.integrator.rtol = rtol;
    on.integrator.atol = off.integrator.atol = 0.1 * rtol;
    off.tire_relaxation = 0;
    const Model mon = applyManeuver(coach, on), moff = applyManeuver(coach, off);
    EXPECT_EQ(mon.extraStates(), moff.extraStates() + 12) << "two states per tire";
    const SimulationResult ron = simulate(mon, maneuverOptions(on)), roff = simulate(moff, maneuverOptions(off));
    // The same equilibrium start (the transient slips equal the steady ones there).
    EXPECT_NEAR(test::channel(ron, "q.chassis.z").front(), test::channel(roff, "q.chassis.z").front(), 1e-9);
    EXPECT_NEAR(test::channel(ron, "tire.fl.fy").front(), test::channel(roff, "tire.fl.fy").front(), 1e-6);
    // The front tire's lateral force passes 2 kN (a tenth of its steady value) later by about
    // the relaxation time σα/V = 0.45 m / 22.2 m/s = 0.020 s.
    const double fy_on = crossing(ron, "tire.fl.fy", 2000.0, 1.0), fy_off = crossing(roff, "tire.fl.fy", 2000.0, 1.0);
    const double tau = 0.4535 / 22.22;
    EXPECT_GT(fy_on - fy_off, 0.5 * tau) << "rtol " << rtol << ": " << fy_on << " vs " << fy_off;
    EXPECT_LT(fy_on - fy_off, 1.5 * tau) << "rtol " << rtol;
    // a_y builds up later: at 0.05 s before and at the input's 50 % point (t_ref = 1.1 s) it is
    // below 80 % of the relaxation-free value (measured 47 % and 73 %). (50 ms later the delayed
    // front force overshoots a little more, and from 2 s on the two runs differ by < 0.5 %.)
    const auto& t = test::channel(ron, "t");
    for (double at : {1.05, 1.10}) {
      size_t k = 0;
      while (t[k] < at - 1e-9) ++k;
      EXPECT_LT(test::channel(ron, "vehicle.cg.ay")[k], 0.8 * test::channel(roff, "vehicle.cg.ay")[k]) << "t " << at;
      EXPECT_GT(test::channel(ron, "vehicle.cg.ay")[k], 0.0) << "t " << at;
    }
    // The steady state is the same.
    const Evaluation eon = evaluateRun(mon, on, ron, nullptr), eoff = evaluateRun(moff, off, roff, nullptr);
    ASSERT_TRUE(eon.has_iso7401 && eoff.has_iso7401);
    EXPECT_NEAR(eon.iso7401.ay_ss, eoff.iso7401.ay_ss, 2e-3 * eoff.iso7401.ay_ss);
    EXPECT_NEAR(eon.iso7401.yaw_rate_ss, eoff.iso7401.yaw_rate_ss, 2e-3 * eoff.iso7401.yaw_rate_ss);
    EXPECT_NEAR(eon.iso7401.roll_ss, eoff.iso7401.roll_ss, 2e-3 * eoff.iso7401.roll_ss);
  }
}

}  // namespace
}  // namespace camber
