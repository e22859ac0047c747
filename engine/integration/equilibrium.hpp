#pragma once
// Steady straight running ("static equilibrium at the target speed"): the state from which every
// vehicle run starts, solved by Newton's method on the equations of motion, not by letting the
// model settle in a recorded run.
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
  int max_iterations = 60;
};

struct EquilibriumReport {
  int iterations = 0;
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

// Solves in place on an assembled `d` (positions/rates/controller states updated).
// Throws NumericalError (time 0) when Newton fails, naming the largest residual's coordinate.
EquilibriumReport solveEquilibrium(Data<double>& d, const EquilibriumOptions& o);

}  // namespace camber
