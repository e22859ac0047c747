// The Newton-matrix Jacobian of the plain run (MultibodyOde::jacobian): difference quotients
// that follow the structure of the equations (exact [0 I 0] rows, velocity columns at the
// unperturbed positions and mass matrix) against plain difference quotients, a full right-hand
// side per state, on mechanisms with loops, redundant constraints, a controller and the coach;
// and the coach's step steer integrated with it against a tight reference, over tolerances,
// beside the same run on CVODES's own difference quotients.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/integration/equilibrium.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

using test::benchmarkModel;
using test::coachFile;

// Structured and plain difference quotients at (t, y), with the increments of CVODES's dense
// difference quotients for the error weights of rtol: each column's largest difference within
// tol of the column's largest entry (the rows ż_i against exact 0 and 1).
void compareJacobians(Data<double>& d, const SolverOptions& so, double rtol, double tol, const std::string& what) {
  MultibodyOde ode(d, so);
  std::vector<double> y;
  ode.stateVector(y);
  const size_t n = y.size();
  const size_t ni = d.part.indep.size();
  // A state with rates: every rate moved by a tenth of its scale, so that velocity terms count.
  for (size_t i = 0; i < ni; ++i) y[ni + i] += 0.1 * (1.0 + std::abs(y[ni + i])) * ((i % 3) - 1.0);
  std::vector<double> f0(n), f(n), ewt(n), js(n * n), jd(n * n);
  const double t = d.t;
  ode.rhs(t, y.data(), f0.data());
  for (size_t i = 0; i < n; ++i) ewt[i] = 1.0 / (rtol * std::abs(y[i]) + 1e-2 * rtol);
  OdeSystem::JacobianContext ctx;
  ctx.fy = f0.data();
  ctx.ewt = ewt.data();
  ctx.h = 1e-3;
  ode.jacobian(t, y.data(), js.data(), ctx);
  // Plain: the same increments, one full evaluation per column.
  double fnorm = 0;
  for (size_t i = 0; i < n; ++i) fnorm += (f0[i] * ewt[i]) * (f0[i] * ewt[i]);
  fnorm = std::sqrt(fnorm / static_cast<double>(n));
  const double u = std::numeric_limits<double>::epsilon();
  const double min_inc = 1000.0 * ctx.h * u * static_cast<double>(n) * fnorm;
  ode.rhs(t, y.data(), f0.data());
  for (size_t j = 0; j < n; ++j) {
    std::vector<double> yp = y;
    const double inc = std::max(std::sqrt(u) * std::abs(y[j]), min_inc / ewt[j]);
    yp[j] += inc;
    ode.rhs(t, yp.data(), f.data());
    for (size_t i = 0; i < n; ++i) jd[j * n + i] = (f[i] - f0[i]) / (yp[j] - y[j]);
  }
  for (size_t j = 0; j < n; ++j) {
    double scale = 0, worst = 0;
    for (size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(jd[j * n + i]));
    for (size_t i = ni; i < n; ++i) worst = std::max(worst, std::abs(js[j * n + i] - jd[j * n + i]));
    EXPECT_LE(worst, tol * scale) << what << " (rtol " << rtol << "): column " << j << " of " << n << ", largest entry " << scale;
    for (size_t i = 0; i < ni; ++i) EXPECT_EQ(js[j * n + i], j == ni + i ? 1.0 : 0.0) << what << ": row " << i << " column " << j;
  }
  EXPECT_GT(ode.velocityEvaluations(), 0) << what;
}

TEST(StructuredJacobian, MatchesFullDifferenceQuotientsOnTheBenchmarks) {
  for (const char* stem : {"a02-four-bar-n2", "a04-bricard", "a05-flyball-governor", "slider-crank", "spring-mass"}) {
    const Model m = loadModel(benchmarkModel(stem));
    for (double rtol : {1e-4, 1e-7, 1e-10}) {
      Data<double> d(m);
      assemble(d);
      compareJacobians(d, {}, rtol, 1e-4, stem);
    }
  }
}

TEST(StructuredJacobian, MatchesFullDifferenceQuotientsOnTheCoach) {
  // Steady running at the maneuvers' speed (tires, speed controller, both suspensions and the
  // steering linkage), with rates added.
  for (const char* stem : {"step-steer", "speed-bumps"}) {
    const Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/" + stem + ".json");
    const Model m = applyManeuver(loadModel(coachFile()), man);
    const SimulationOptions opt = maneuverOptions(man);
    for (double rtol : {1e-4, 1e-7}) {
      Data<double> d(m);
      assemble(d, opt.t_start, opt.solver);
      EquilibriumOptions eo;
      eo.speed = opt.equilibrium_speed;
      solveEquilibrium(d, eo);
      compareJacobians(d, opt.solver, rtol, 1e-4, stem);
    }
  }
}

// The step steer (3 s) at three tolerances, on the structured Jacobian and on CVODES's own:
// lateral acceleration and roll within a few times the tolerance of an rtol 1e-10 reference
// (both ways), errors falling with the tolerance, and step counts within 20 % of each other.
TEST(StructuredJacobian, CoachStepSteerAsAccurateAsOnCvodesDifferenceQuotients) {
  const Model coach = loadModel(coachFile());
  auto run = [&](double rtol, bool structured) {
    Maneuver man = test::coachManeuver("step-steer", 3.0, rtol);
    man.integrator.atol = rtol < 1e-9 ? 1e-12 : 1e-2 * rtol;
    SimulationOptions opt = maneuverOptions(man);
    opt.structured_jacobian = structured;
    return simulate(applyManeuver(coach, man), opt);
  };
  const SimulationResult ref = run(1e-10, false);
  auto error = [&](const SimulationResult& r, const char* ch) {
    const auto& a = test::channel(r, ch);
    const auto& b = test::channel(ref, ch);
    double worst = 0, scale = 0;
    for (size_t k = 0; k < b.size(); ++k) {
      worst = std::max(worst, std::abs(a[k] - b[k]));
      scale = std::max(scale, std::abs(b[k]));
    }
    return worst / scale;
  };
  double prev_s = 1e300;
  for (double rtol : {1e-4, 1e-5, 1e-6}) {
    const SimulationResult s = run(rtol, true), q = run(rtol, false);
    EXPECT_TRUE(s.stats.exact_jacobian);
    EXPECT_FALSE(q.stats.exact_jacobian);
    EXPECT_GT(s.velocity_evaluations, 0);
    for (const char* ch : {"vehicle.ay", "vehicle.roll"}) {
      const double es = error(s, ch), eq = error(q, ch);
      EXPECT_LT(es, 30 * rtol) << ch << " at rtol " << rtol << " (CVODES's difference quotients: " << eq << ")";
      EXPECT_LT(eq, 30 * rtol) << ch << " at rtol " << rtol;
    }
    const double es = error(s, "vehicle.ay");
    EXPECT_LT(es, prev_s) << "rtol " << rtol;
    prev_s = es;
    const double ratio = static_cast<double>(s.stats.steps) / static_cast<double>(q.stats.steps);
    EXPECT_GT(ratio, 0.8) << "rtol " << rtol << ": " << s.stats.steps << " steps against " << q.stats.steps;
    EXPECT_LT(ratio, 1.2) << "rtol " << rtol << ": " << s.stats.steps << " steps against " << q.stats.steps;
  }
}

}  // namespace
}  // namespace camber
