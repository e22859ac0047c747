// Static equilibrium of the coach across the design box of the air springs' relaxed lengths
// (l0_f, l0_r: Table 1 #2, #10, 0.5-1.5 x their initial values), and the stopping test of the
// position problem where rounding keeps the closure residual above its absolute tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/linearization.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

constexpr double kL0 = 0.2344;  // initial l0_f and l0_r of models/coach/coach.json [m]

std::string coachPath() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }
Maneuver stepSteer() {
  return loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json");
}

Model coachAt(double f_front, double f_rear) {
  return applyManeuver(loadModel(coachPath(), {{"l0_f", f_front * kL0}, {"l0_r", f_rear * kL0}}), stepSteer());
}

double totalMass(const Model& m) {
  double s = 0;
  for (const Body& b : m.bodies) s += b.mass.value;
  return s;
}

int coord(const Model& m, const std::string& name) {
  for (int k = 0; k < m.nq(); ++k)
    if (m.coordName(k) == name) return k;
  throw std::runtime_error("no coordinate " + name);
}

struct DesignPoint {
  double front, rear;  // factors on the initial l0_f, l0_r
};
std::ostream& operator<<(std::ostream& os, const DesignPoint& p) {
  return os << "l0_f x" << p.front << ", l0_r x" << p.rear;
}

class CoachDesign : public ::testing::TestWithParam<DesignPoint> {};

// At every design point where the coach can stand, the solver finds its steady straight running
// from the assembled (reference) configuration, however far the ride height moves, and the state
// is an equilibrium in physical terms: the unbalanced generalized forces are tiny against the
// weight, the tire loads carry the weight, the loops are closed, the air springs compressed.
TEST_P(CoachDesign, EquilibriumBalancesTheWeight) {
  const DesignPoint p = GetParam();
  const Model m = coachAt(p.front, p.rear);
  Data<double> d(m);
  assemble(d);
  EquilibriumOptions eo;
  eo.speed = stepSteer().speed;
  const EquilibriumReport rep = solveEquilibrium(d, eo);
  EXPECT_LE(rep.residual, eo.tolerance);

  // Re-evaluate at the solution (the workspace holds it) and read the reduced dynamics.
  MultibodyOde ode(d, SolverOptions{});
  std::vector<double> y;
  ode.stateVector(y);
  ode.evaluate(0.0, y.data());
  const double W = totalMass(m) * 9.81;

  // Unbalanced generalized forces on the coordinates that must be at rest: the residual
  // accelerations z̈_e times the reduced mass matrix, M̂_ee z̈_e (N, or N m: against the weight
  // times 1 m). The lateral position and yaw are free in steady straight running; their
  // accelerations (the coach's slow drift from its asymmetric steering box, docs/coach.md) are
  // bounded separately.
  const EquilibriumLayout lay = equilibriumLayout(d);
  const int ni = static_cast<int>(d.part.indep.size());
  std::vector<int> eqs;
  for (int e : lay.equations)
    if (e >= ni && e < 2 * ni) eqs.push_back(e - ni);  // controller rows: speed error, below
  double worst = 0;
  std::string worst_name;
  for (int i : eqs) {
    double f = 0;
    for (int j : eqs) f += d.Mhat(i, j) * d.zdd_i(j);
    if (std::abs(f) > worst) {
      worst = std::abs(f);
      worst_name = m.coordName(d.part.indep[static_cast<size_t>(i)]);
    }
  }
  EXPECT_LT(worst, 1e-6 * W) << "largest unbalanced generalized force on " << worst_name;
  EXPECT_LT(std::abs(d.zdd(coord(m, "chassis.y"))), 1e-3 * 9.81);      // 7e-5 m/s² at the initial design
  EXPECT_LT(std::abs(d.zdd(coord(m, "chassis.yaw"))), 1e-3);           // rad/s²
  for (Eigen::Index c = 0; c < d.xc_dot.size(); ++c) EXPECT_LT(std::abs(d.xc_dot(c)), 1e-8) << "speed error";

  // The tire loads carry the weight; the axle loads balance its moment about the rear axle
  // (within 1 %: rolling resistance and the tires' own moments, about 0.2 %, are left out).
  double fz = 0, front = 0, rear = 0, x_front = 0, x_rear = 0;
  int nf = 0, nr = 0;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    if (m.forces[k].kind != ForceElement::Kind::Tire) continue;
    EXPECT_TRUE(d.tires[k].contact) << m.forces[k].name;
    EXPECT_GT(d.tires[k].fz, 0.0) << m.forces[k].name;
    fz += d.tires[k].fz;
    const double x = d.c[static_cast<size_t>(m.forces[k].body_a)](0);
    if (x > -3.0) {
      front += d.tires[k].fz;
      x_front += x;
      ++nf;
    } else {
      rear += d.tires[k].fz;
      x_rear += x;
      ++nr;
    }
  }
  EXPECT_NEAR(fz, W, 1e-6 * W);
  EXPECT_NEAR(front + rear, W, 1e-6 * W);
  x_front /= nf;
  x_rear /= nr;
  double mx = 0;
  for (size_t b = 0; b < m.bodies.size(); ++b) mx += m.bodies[b].mass.value * 9.81 * d.c[b](0);
  EXPECT_NEAR(front * (x_front - x_rear), mx - W * x_rear, 0.01 * std::abs(mx - W * x_rear));

  // The loops are closed (every constraint row, not only the independent ones).
  double phi = 0;
  for (Eigen::Index i = 0; i < d.phi.size(); ++i) phi = std::max(phi, std::abs(d.phi(i)));
  EXPECT_LT(phi, 1e-10);

  // Air springs: positive length, in compression, and the same left and right.
  std::map<std::string, double> len;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::PointSpringDamper || e.stiffness.value == 0.0) continue;
    const ElementState<double> st = elementState(d, k);
    EXPECT_GT(st.length, 0.0) << e.name;
    EXPECT_LT(st.force, 0.0) << e.name;
    len[e.name] = st.length;
  }
  EXPECT_NEAR(len["spring_fl"], len["spring_fr"], 1e-3);
  EXPECT_NEAR(len["spring_rl_rear"], len["spring_rr_rear"], 1e-3);
}

// Corners and inside of the box where an equilibrium exists (the front suspension collapses for
// l0_f below about 0.765 x 0.2344 m, the rear for l0_r below about 0.56 x: see the next tests).
INSTANTIATE_TEST_SUITE_P(Box, CoachDesign,
                         ::testing::Values(DesignPoint{1.0, 1.0}, DesignPoint{1.5, 1.5}, DesignPoint{0.7857, 0.5714},
                                           DesignPoint{0.7857, 1.5}, DesignPoint{1.5, 0.5714},
                                           DesignPoint{1.2, 0.8}, DesignPoint{0.9, 1.3}));

// Where no equilibrium exists the message says so, at t = 0, with the springs that give way.
// (At 0.7857 x 0.5 and 0.5 x 1.2857 the earlier Newton solver returned "equilibria" with the air
// springs pulling: the rear springs, or the front wishbones, gone through their dead position.)
TEST(CoachDesignLimits, NoEquilibriumNamesTheCollapsingSprings) {
  const std::vector<std::tuple<double, double, std::vector<std::string>>> cases = {
      {0.7857, 0.5, {"spring_rl_rear", "spring_rr_rear"}},
      {0.5, 1.2857, {"spring_fl", "spring_fr"}},
      {0.5, 1.0, {"spring_fl", "spring_fr"}},
      {1.0, 0.5, {"spring_rl_rear", "spring_rr_rear"}},
      {0.5, 0.5, {"spring_fl", "spring_fr"}},
      {0.5, 1.5, {"spring_fl", "spring_fr"}},
      {1.5, 0.5, {"spring_rl_rear", "spring_rr_rear"}}};
  for (const auto& [ff, fr, springs] : cases) {
    const Maneuver man = stepSteer();
    const Model m = coachAt(ff, fr);
    try {
      simulate(m, maneuverOptions(man));
      ADD_FAILURE() << ff << " x " << fr << ": expected a NumericalError";
    } catch (const NumericalError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.time(), 0.0) << msg;
      EXPECT_NE(msg.find("no static equilibrium"), std::string::npos) << msg;
      EXPECT_NE(msg.find("limit point"), std::string::npos) << msg;
      for (const std::string& s : springs) EXPECT_NE(msg.find(s), std::string::npos) << s << ": " << msg;
    }
  }
}

// The boundary the solver draws is the physical one. Following the equilibrium from the initial
// design while l0_f is lowered in small steps (each solve starting from the last equilibrium),
// the branch ends between 0.1789 m and 0.1797 m; the solver started from the reference
// configuration finds the equilibrium just above that and reports none just below. Near the end
// of the branch the front bounce frequency falls towards zero (the static stiffness vanishes).
TEST(CoachDesignLimits, FrontBoundaryIsTheLimitPointOfTheEquilibriumBranch) {
  const Maneuver man = stepSteer();
  const Model m = coachAt(1.0, 1.0);
  Data<double> d(m);
  assemble(d);
  EquilibriumOptions eo;
  eo.speed = man.speed;
  solveEquilibrium(d, eo);
  const int pf = m.findParameter("l0_f");
  double last_ok = kL0;
  for (double l0 = kL0; l0 > 0.170; l0 -= 0.0004) {
    d.params[static_cast<size_t>(pf)] = l0;
    try {
      solveEquilibrium(d, eo);
      last_ok = l0;
    } catch (const NumericalError&) {
      break;
    }
  }
  EXPECT_GT(last_ok, 0.1785);
  EXPECT_LT(last_ok, 0.1800);

  auto solvesFromReference = [&](double l0) {
    const Model mm = applyManeuver(loadModel(coachPath(), {{"l0_f", l0}}), man);
    Data<double> dd(mm);
    assemble(dd);
    try {
      solveEquilibrium(dd, eo);
      return true;
    } catch (const NumericalError&) {
      return false;
    }
  };
  EXPECT_TRUE(solvesFromReference(last_ok + 0.0004));
  EXPECT_FALSE(solvesFromReference(last_ok - 0.0010));

  // Front bounce (body_front z) of the linearized coach: 1.05 Hz at the initial design.
  auto frontBounce = [&](double l0) {
    const Model mm = applyManeuver(loadModel(coachPath(), {{"l0_f", l0}}), man);
    Data<double> dd(mm);
    assemble(dd);
    solveEquilibrium(dd, eo);
    double f = 0;
    for (const LinearMode& md : linearModes(dd, SolverOptions{}))
      if (md.body == "body_front" && md.motion == "z" && md.frequency_hz > 0.05) return md.frequency_hz;
    return f;
  };
  const double f_nominal = frontBounce(kL0), f_near = frontBounce(last_ok + 0.0004);
  std::printf("front branch ends at l0_f = %.4f m; front bounce %.3f Hz (initial design), %.3f Hz at %.4f m\n",
              last_ok, f_nominal, f_near, last_ok + 0.0004);
  EXPECT_NEAR(f_nominal, 1.05, 0.05);
  EXPECT_GT(f_near, 0.0);
  EXPECT_LT(f_near, 0.5 * f_nominal);
}

// ---------------------------------------------------------------------------------------------
// Position problem: the scale-aware stopping test
// ---------------------------------------------------------------------------------------------

// The coach moved 100 km away from the origin: rounding of the ground positions (1.5e-11 m at
// 1e5 m) keeps ‖Φ‖∞ above the absolute tolerance of 1e-12, so the absolute test alone cannot be
// met and the Newton iteration fails (position_rounding = 0 restores that test alone). With the
// rounding-level test the problem converges, to the same dependent coordinates as at the origin
// (the constraints are translation invariant).
TEST(PositionProblem, ConvergesAtTheRoundingLevelFarFromTheOrigin) {
  const Model m = loadModel(coachPath());
  Data<double> d0(m);
  assemble(d0);
  const VecX<double> z_ref = d0.z;

  auto farAway = [&](const SolverOptions& so) {
    Data<double> d(m);
    assemble(d);
    d.z(coord(m, "chassis.x")) += 1e5;
    d.z(coord(m, "chassis.y")) += 1e5;
    for (int k : d.part.dep) d.z(k) += 1e-3;  // start the iteration away from the solution
    solvePosition(d, 0.0, so);
    return d;
  };
  SolverOptions absolute_only;
  absolute_only.position_rounding = 0.0;
  EXPECT_THROW(farAway(absolute_only), NumericalError);

  const SolverOptions so;
  Data<double> d = farAway(so);
  double err = 0;
  for (int r : d.part.rows) err = std::max(err, std::abs(d.phi(r)));
  EXPECT_GT(err, so.position_tol) << "the absolute test would have been enough: the test proves nothing";
  const VecX<double> sigma = constraintRoundingScales(d);
  for (int r : d.part.rows)
    EXPECT_LE(std::abs(d.phi(r)), so.position_rounding * std::numeric_limits<double>::epsilon() * sigma(r)) << "row " << r;
  EXPECT_LT(err, 1e-9);
  for (int k : d.part.dep) EXPECT_NEAR(d.z(k), z_ref(k), 1e-8) << m.coordName(k);
}

// The rounding-level test does not accept what is not a solution: a drop link 3 m long cannot be
// closed, and the position problem still fails with its residual and rounding level.
TEST(PositionProblem, UnclosableLoopStillFails) {
  Model m = loadModel(coachPath());
  Data<double> d(m);
  assemble(d);
  bool changed = false;
  for (ConstraintRow& cr : m.rows)
    if (cr.kind == ConstraintRow::Kind::Distance && std::abs(cr.length.value - 0.15) < 1e-9 && cr.length.param < 0) {
      cr.length.value = 3.0;  // a front drop link (0.15 m) stretched to 3 m
      changed = true;
      break;
    }
  ASSERT_TRUE(changed);
  resolveConstants(d);  // the workspace keeps the model's lengths resolved, like its masses
  try {
    solvePosition(d, 0.0, SolverOptions{});
    ADD_FAILURE() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("position problem did not converge"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rounding level"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace camber
