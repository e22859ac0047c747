#pragma once
// Steady straight running ("static equilibrium at the target speed"): the state from which every
// vehicle run starts, solved by Newton's method on the equations of motion (globalised by a
// continuation on the load path when the design moves the ride height far from the reference
// configuration), not by letting the model settle in a recorded run.
//
// Unknowns: positions of the independent coordinates that are not cyclic, rates of the wheel
// spins, the forward rate of the first cyclic coordinate (longitudinal position) and the
// controller states. Equations: zero accelerations of every independent coordinate except the
// other cyclic ones (lateral position and yaw, which a straight run leaves free), and zero rate of
// every controller state (speed error). All other rates are zero.
#include <string>
#include <vector>

#include "engine/integration/simulation.hpp"

namespace camber {

struct EquilibriumOptions {
  double speed = 0.0;  // forward speed [m/s] (first cyclic coordinate) without a speed controller;
                       // with one, its target speed decides
  double tolerance = 1e-8;     // max |residual| (accelerations m/s², rad/s²; speed error m/s)
  int max_iterations = 60;     // Newton iterations of the first attempt and of the final one
  // Largest change of an unknown per Newton step [m or rad; rates relative to their initial
  // value]; the continuation steps take at most half of it.
  double trust_radius = 0.1;
  int max_continuation_steps = 400;
};

struct EquilibriumReport {
  int iterations = 0;           // Newton iterations in all (continuation correctors included)
  int continuation_steps = 0;   // 0: Newton from the initial guess sufficed
  double residual = 0.0;
  std::vector<std::string> unknowns;
};

// The equilibrium problem in terms of the ODE state y = [z_i; ż_i; x_c] of MultibodyOde on the
// current partition: which components of y are unknowns, which components of ẏ must vanish.
// (Lateral position, yaw and wheel spin angles are free; all other rates are zero.)
struct EquilibriumLayout {
  std::vector<int> unknowns;   // indices into y
  std::vector<int> equations;  // indices into ẏ
};
EquilibriumLayout equilibriumLayout(const Data<double>& d);

// Solves in place on an assembled `d` (positions/rates/controller states updated), starting from
// the assembled configuration: Newton while it converges with full steps inside the trust radius,
// otherwise continuation on the load path r(u) = (1 - λ) r(u0), λ from 0 to 1 (docs/formulation.md,
// "Solvers and their stopping tests"). Throws NumericalError (time 0): "no static equilibrium ..."
// with the limit point's springs and collapse mode when the path turns back before λ = 1 (the
// static stiffness vanishes: no equilibrium on it), "... not found ..." naming the largest
// residual's coordinate when the solver itself fails.
EquilibriumReport solveEquilibrium(Data<double>& d, const EquilibriumOptions& o);

}  // namespace camber
