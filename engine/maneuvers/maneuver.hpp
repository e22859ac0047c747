#pragma once
// Maneuvers (JSON files, every value editable; see docs/maneuvers.md): a step steer after
// ISO 7401 and a run over pairs of speed bumps. A maneuver adapts a vehicle model (road,
// steering driver, controller target speed) and sets the run's times and tolerances.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "engine/integration/simulation.hpp"

namespace camber {

struct Maneuver {
  // SteadyState: ISO 4138 steady-state circular driving, constant-speed method (the steering
  // ramps linearly and slowly from t0 at `rate` to `amplitude`; engine/maneuvers/iso4138.hpp).
  // LaneChange: ISO 3888-1 double lane change driven by a path-following driver
  // (Model::PathFollower; engine/maneuvers/iso3888.hpp).
  enum class Kind { StepSteer, SpeedBumps, Straight, SteadyState, LaneChange } kind = Kind::Straight;
  std::string name, file;
  double speed = 0.0;          // target forward speed [m/s]
  double t_end = 5.0, dt_out = 0.01;
  // Step steer: the steering actuator ramps from 0 at t0 at `rate` to `amplitude`.
  double steer_t0 = 1.0, steer_rate = 0.0, steer_amplitude = 0.0;
  // The amplitude and rate are steering-wheel values (rad, rad/s), divided by the vehicle's
  // steering_ratio to drive the actuator (`steering.wheel_amplitude`, `.wheel_rate`).
  bool steer_wheel = false;
  double transient_t0 = 0.0, transient_t1 = 0.0;  // handling objective interval [s]
  double ay_min = 0.5, ay_max = 2.0;  // steady state: the a_y window of the gradients [m/s²]
  // Lane change: the path and the driver (gain in steering-wheel rad per m, converted with the
  // vehicle's steering_ratio by applyManeuver), the vehicle's footprint for the cones (width,
  // front and rear ends ahead of and behind its centre of mass) [m].
  LanePath path;
  double driver_preview_time = 1.0, driver_gain = 1.0, driver_frequency = 2.0, driver_damping = 0.7, driver_eye_x = 0.0;
  // A two-point driver's near point (near_gain 0: single point).
  double driver_near_preview_time = 0.0, driver_near_gain = 0.0;
  double vehicle_width = 2.5, vehicle_front = 6.0, vehicle_rear = 6.0;
  Road road;
  // "tires": {"relaxation": true|false}: first-order tire relaxation on every tire of the vehicle
  // (on by default in the ISO transient maneuvers), or off; -1: as the model file has it.
  int tire_relaxation = -1;
  IntegratorOptions integrator;
  // The comfort objective of a bump or straight run (docs/maneuvers.md, "comfort"): the paper's
  // ψc of the bodywork's vertical acceleration (default), or after ISO 2631-1 the weighted r.m.s.
  // value or the VDV of a measuring point's acceleration along one intermediate axis (Wk on z,
  // Wd on x and y).
  struct Comfort {
    enum class Measure { Paper, Iso2631Rms, Iso2631Vdv } measure = Measure::Paper;
    std::string point;  // measuring point (Model::points)
    int axis = 2;       // 0 x, 1 y, 2 z
    bool given = false; // the file has a "comfort" block (a straight run has an objective only then)
  } comfort;
  // The objective this maneuver defines: "handling" (step steer), "comfort" (bumps; a straight
  // run with a "comfort" block), "understeer" (steady state: the ISO 4138 understeer gradient),
  // "path_error" (lane change: the r.m.s. lateral deviation from the reference path),
  // or "" (a straight run without a comfort block).
  std::string objective() const;
};

// Load and validate (InputError naming the file and JSON pointer).
Maneuver loadManeuver(const std::string& path);
// The same from a parsed document (a project's inline maneuver): errors name `file` and JSON
// pointers below `pointer`.
Maneuver parseManeuver(const nlohmann::json& doc, const std::string& file, const std::string& pointer);

// The model as the maneuver drives it: road, steering function, controller targets.
Model applyManeuver(const Model& vehicle, const Maneuver& man);

// Simulation options of the maneuver (starting from steady straight running at its speed).
SimulationOptions maneuverOptions(const Maneuver& man);

}  // namespace camber
