#pragma once
// Objectives and constraints of the paper's section 4, with exact gradients from the state
// sensitivities (never by finite differences):
//   handling (eq. 10)  ψh = -∫_{t0}^{t1} a_y dt over the step steer's transient interval,
//                      ∂ψh/∂b = -∫ ∂a_y/∂b dt (eq. 11);
//   comfort (eq. 12)   ψc = sqrt(∫_0^T z̈² dt) over the bump run, z̈ the bodywork vertical
//                      acceleration (vehicle.az), ∂ψc/∂b = (1/ψc) ∫ z̈ ∂z̈/∂b dt (eq. 13).
//   understeer (ISO 4138, steady_state runs) K' = d(δ_sw / i - L / R) / d a_y, the least-squares
//                      slope over the run's a_y window (iso4138.hpp), its gradient the derivative
//                      of that slope over the same samples;
//   path_error (ISO 3888-1 lane change) the r.m.s. over the run of the centre of mass's lateral
//                      deviation from the reference path, e = y - y_ref(x), de = dy - y_ref'(x) dx;
//   or, when the maneuver's `comfort` block asks for it, ISO 2631-1 at a measuring point: the
//   weighted r.m.s. a_w or the VDV of the point's Wk / Wd-weighted acceleration
//   (engine/optimization/iso2631.hpp), gradients through the same linear filter.
// The integrals are trapezoidal sums over the output samples (the same rule for the value and
// its gradient, so the gradient is the exact derivative of the computed value).
// Constraints, feasible when ≤ 0, aggregated over all tires and samples by the
// Kreisselmeier–Steinhauser function KS(g) = g_max + ln(Σ exp(ρ (g_i - g_max))) / ρ, a smooth
// upper bound of max g_i (overshoot at most ln(N) / ρ):
//   grip     g = u - u_limit, u the friction utilisation of each tire (tire.<name>.grip);
//   contact  g = (F_min - Fz) / F_nominal, Fz each tire's vertical load.
#include <string>
#include <vector>

#include "engine/maneuvers/iso3888.hpp"
#include "engine/maneuvers/iso4138.hpp"
#include "engine/maneuvers/iso7401.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

namespace camber {

struct ObjectiveOptions {
  double grip_limit = 0.8;   // largest allowed friction utilisation [-]
  double min_load = 2000.0;  // smallest allowed tire vertical load [N]
  double ks_rho = 200.0;     // KS aggregation parameter (larger: closer to the maximum)
};

struct Criterion {
  std::string name, unit, description;
  double value = 0.0;
  double exact_max = 0.0;                    // constraints: the non-smooth maximum of g
  std::vector<double> gradient;              // d value / d b_j, per chosen parameter
  std::vector<double> gradient_normalised;   // d value / d b̃_j = (upper - lower) d value / d b_j
};

struct Evaluation {
  std::string maneuver;
  // Step steers: the ISO 7401 metrics of the run (engine/maneuvers/iso7401.hpp), the input as a
  // steering-wheel angle when the vehicle has a steering_ratio (steer_is_wheel), else the
  // actuator's; a_y at the vehicle's centre of mass, the sprung mass's roll.
  bool has_iso7401 = false, steer_is_wheel = false;
  StepSteerMetrics iso7401;
  // Steady-state runs: the ISO 4138 gradients (iso4138.hpp) and the linear bicycle model of the
  // same vehicle (axles by the wheel centres' x: the front axle the tires within 0.5 m of the
  // foremost, the rear axle all others).
  // Lane changes: the ISO 3888-1 metrics (iso3888.hpp).
  bool has_iso3888 = false;
  LaneChangeMetrics iso3888;
  bool has_iso4138 = false;
  SteadyStateMetrics iso4138;
  struct Bicycle {
    std::vector<std::string> front_tires, rear_tires;
    double front_load = 0, rear_load = 0;  // [N] static axle loads
    double front_cornering_stiffness = 0, rear_cornering_stiffness = 0;  // [N/rad] sums of dFy/dα
    double understeer_gradient = 0;  // [rad/(m/s²)] (W_f / C_f - W_r / C_r) / g
    // With the tires' aligning moments (pneumatic trails) in the yaw balance: C_M = the axle's
    // aligning stiffness, -dMz/dα per unit of its cornering force's sign [N m/rad];
    // K = m (C_r b + C_Mr - C_f a + C_Mf) / (C_f C_r L + C_f C_Mr - C_r C_Mf), a and b the centre
    // of mass's distances to the front and rear axle (from the static loads).
    double front_aligning_stiffness = 0, rear_aligning_stiffness = 0;
    double understeer_gradient_aligning = 0;  // [rad/(m/s²)]
  } bicycle;
  std::vector<int> params;
  Criterion objective, grip, contact;
  double wall_seconds = 0.0;
  long steps = 0;
};

// Runs the maneuver on `model` (already adapted by applyManeuver) once, with sensitivities when
// `params` is not empty, and evaluates its objective and the two constraints.
Evaluation evaluateManeuver(const Model& model, const Maneuver& man, const std::vector<int>& params,
                            const ObjectiveOptions& o = {});

// The same from finished runs (for tests and for callers that already have the run):
// sens may be null (no gradients).
Evaluation evaluateRun(const Model& model, const Maneuver& man, const SimulationResult& run,
                       const SensitivityResult* sens, const ObjectiveOptions& o = {});

}  // namespace camber
