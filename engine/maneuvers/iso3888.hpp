#pragma once
// ISO 3888-1 double lane change: the course's gates (lanes of sections 1, 3 and 5 marked by cones)
// from the path and the vehicle's width, and the metrics of a run: the centre of mass's lateral
// deviation from the reference path (largest and r.m.s. over the run), the peaks of lateral
// acceleration, yaw rate and steering-wheel angle, and the smallest clearance of the vehicle's
// footprint corners to the lane edges while inside a gated section (negative: a cone is hit).
// Lane widths after ISO 3888-1 for a vehicle of width W: 1.1 W + 0.25 m (entry), 1.2 W + 0.25 m
// (side lane), 1.3 W + 0.25 m, at most 3 m, wider than W (exit).
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace camber {

struct LaneGate {
  std::string name;
  double x0, x1, yc, width;  // [m]
};

struct LaneChangeMetrics {
  double path_error_max = 0, path_error_rms = 0;  // [m]
  double ay_peak = 0, yaw_rate_peak = 0, steer_peak = 0;  // [m/s², rad/s, rad]
  double min_clearance = 0;  // [m], negative: a cone is hit
  bool cones_hit = false;
  std::string worst_gate;
  double worst_x = 0;  // [m] where the smallest clearance occurs (the corner's x)
};

std::vector<LaneGate> laneGates(const LanePath& p, double vehicle_width);

// r.m.s. of e over t: sqrt(∫ e² dt / T) by the trapezoid rule, and its derivative along de.
double rmsOver(const std::vector<double>& t, const std::vector<double>& e);
double rmsDerivative(const std::vector<double>& t, const std::vector<double>& e, const std::vector<double>& de);

// Channels sampled together: the centre of mass's x, y (ground), the heading ψ, a_y, yaw rate and
// the steering-wheel angle; the footprint: width and the front and rear ends' distances ahead of
// and behind the centre of mass.
LaneChangeMetrics laneChangeMetrics(const std::vector<double>& t, const std::vector<double>& x,
                                    const std::vector<double>& y, const std::vector<double>& yaw,
                                    const std::vector<double>& ay, const std::vector<double>& yaw_rate,
                                    const std::vector<double>& steer, const LanePath& p, double width,
                                    double front, double rear);

}  // namespace camber
